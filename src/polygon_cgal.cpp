// The one translation unit with CGAL's Boolean set operations (slow to
// compile): the concurrent polygon by Boolean intersection over the sqrt
// kernel, and the criterion recomputed with CGAL predicates for the tests.
#include "cgal_core_quiet.hpp"  // first: CORE writes no file and ends no process

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel_with_sqrt.h>
#include <CGAL/Lazy_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <climits>
#include <iterator>
#include <vector>

#include "cgal_reference.hpp"
#include "concur/criterion.hpp"
#include "polygon_cgal.hpp"

namespace concur::detail {
namespace {

// The sqrt kernel (Simple_cartesian<CORE::Expr> in CGAL 5.5) made lazy: every
// construction carries an interval approximation and predicates are filtered,
// so CORE's exact evaluation only runs when an interval cannot decide.
using exact_kernel = CGAL::Exact_predicates_exact_constructions_kernel_with_sqrt;
using kernel = CGAL::Lazy_kernel<exact_kernel>;
using ft = kernel::FT;  // Lazy_exact_nt<CORE::Expr>
using point = kernel::Point_2;
using vec = kernel::Vector_2;
using polygon = CGAL::Polygon_2<kernel>;
using polygon_with_holes = CGAL::Polygon_with_holes_2<kernel>;

/// The lazy number z 2^e: its interval from concur's enclosure (field.hpp),
/// its CORE value, an error-free BigFloat, built only when an exact
/// evaluation asks for it (most grasps never do).  The rep follows CGAL
/// 5.5's own constants (Lazy_exact_Cst in CGAL/Lazy_exact_nt.h).
struct dyadic_constant final : public CGAL::Lazy_exact_nt_rep<CORE::Expr> {
  dyadic_constant(const mpz_class& z, long e, const CGAL::Interval_nt<false>& i)
      : CGAL::Lazy_exact_nt_rep<CORE::Expr>(i), z_(z), e_(e) {}
  void update_exact() const override {
    auto* pet = new Indirect(CORE::Expr(CORE::BigFloat(CORE::BigInt(z_.get_mpz_t()), e_)));
    this->keep_at(pet);
    this->set_ptr(pet);
  }

 private:
  mpz_class z_;
  long e_;
};

/// z * 2^e, exactly.
ft scaled(const mpz_class& z, long e) {
  const std::pair<double, double> i = [&] {
    const CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);  // enclose's rounding
    return enclose(z, e);
  }();
  return ft(new dyadic_constant(z, e, CGAL::Interval_nt<false>(i.first, i.second)));
}

/// The sectors as CGAL cones: apex and the two boundary directions, in the
/// interval frame's power-of-two scaling (so that every approximation the lazy
/// kernel keeps is finite).
struct cone {
  point apex;
  vec minus, plus;
};

/// Where the cones are moved to: (11/16, 13/16) 2^t, 2^t at least the
/// apexes' largest coordinate.  The frame puts apex 1 at the origin and
/// apex 2 on the x axis, so that many of the sweep's points had a
/// coordinate exactly 0 or next to it, whose interval CORE can only give
/// after proving its sign (root bounds): translated, the Boolean
/// intersection is the same set moved, and such coordinates are rare.
std::array<long, 2> offset_of(const prepared& pr, long& t) {
  t = 0;
  for (int i = 0; i < 3; ++i)
    for (const mpz_class& z : pr.data().apex(i))
      if (sgn(z) != 0) t = std::max(t, static_cast<long>(mpz_sizeinbase(z.get_mpz_t(), 2)));
  t -= pr.apex_exponent() + 4;  // the offset's numerators 11 and 13 are over 2^4
  return {11, 13};
}

std::array<cone, 3> cones(const prepared& pr, std::array<double, 2>* moved = nullptr) {
  long t = 0;
  const std::array<long, 2> off = offset_of(pr, t);
  const long a = pr.apex_exponent();
  const std::array<ft, 2> shift = {scaled(mpz_class(off[0]), t), scaled(mpz_class(off[1]), t)};
  if (moved) *moved = {std::ldexp(static_cast<double>(off[0]), static_cast<int>(t)), std::ldexp(static_cast<double>(off[1]), static_cast<int>(t))};
  std::array<cone, 3> c;
  for (int i = 0; i < 3; ++i) {
    const sector_exact& s = pr.data().exact_sector(i);  // with its integer data
    const long g = pr.data().direction_exponent(i), h = pr.data().radicand_exponent(i);
    const ft root = CGAL::sqrt(scaled(s.d, -2 * h));
    const vec sv(scaled(s.s[0], -g), scaled(s.s[1], -g)), wv(scaled(s.w[0], h - g), scaled(s.w[1], h - g));
    c[i] = {point(scaled(pr.data().apex(i)[0], -a) + shift[0], scaled(pr.data().apex(i)[1], -a) + shift[1]),
            sv - root * wv, sv + root * wv};
  }
  return c;
}

polygon clip_triangle(const cone& c, const ft& lambda) {
  polygon p;
  p.push_back(c.apex);
  p.push_back(c.apex + lambda * c.minus);
  p.push_back(c.apex + lambda * c.plus);  // counter-clockwise: cross(d-, d+) > 0
  return p;
}

location locate(const cone& c, const point& p) {
  const CGAL::Orientation a = CGAL::orientation(c.apex, c.apex + c.minus, p);  // cross(d-, p - r) sign
  const CGAL::Orientation b = CGAL::orientation(c.apex, p, c.apex + c.plus);   // cross(p - r, d+) sign
  if (a == CGAL::LEFT_TURN && b == CGAL::LEFT_TURN) return location::inside;
  if (a != CGAL::RIGHT_TURN && b != CGAL::RIGHT_TURN) return location::boundary;
  return location::outside;
}

}  // namespace

bool cgal_frame_fits(const prepared& pr) {
  // log2 of the magnitude of every number cones() builds on (z 2^e: between
  // size + e - 1 and size + e), zeros aside.
  long lo = LONG_MAX, hi = LONG_MIN;
  auto add = [&](const mpz_class& z, long e) {
    if (sgn(z) == 0) return;
    const long top = static_cast<long>(mpz_sizeinbase(z.get_mpz_t(), 2)) + e;
    lo = std::min(lo, top - 1);
    hi = std::max(hi, top);
  };
  const long a = pr.apex_exponent();
  for (int i = 0; i < 3; ++i) {
    const sector_exact& s = pr.data().exact_sector(i);
    const long g = pr.data().direction_exponent(i), h = pr.data().radicand_exponent(i);
    for (int c = 0; c < 2; ++c) {
      add(pr.data().apex(i)[static_cast<std::size_t>(c)], -a);
      add(s.s[static_cast<std::size_t>(c)], -g);
      add(s.w[static_cast<std::size_t>(c)], h - g);
    }
    add(s.d, -2 * h);
  }
  return lo == LONG_MAX || (hi - lo <= 300 && hi <= 300 && lo >= -300);
}

cgal_region cgal_intersection(const prepared& pr, const std::array<double, 3>& lambda, bool with_triangle) {
  std::array<double, 2> moved;
  const auto c = cones(pr, &moved);
  // One sweep over all the clipped sectors (Polygon_set_2's multi-way
  // intersection): far cheaper than pairwise intersections, whose results
  // would feed constructed points into the next sweep.
  CGAL::Polygon_set_2<kernel> set;
  set.insert(clip_triangle(c[0], ft(lambda[0])));
  std::vector<polygon> rest = {clip_triangle(c[1], ft(lambda[1])), clip_triangle(c[2], ft(lambda[2]))};
  if (with_triangle) {
    polygon contact;
    for (int i = 0; i < 3; ++i) contact.push_back(c[i].apex);  // counter-clockwise by the choice of K
    rest.push_back(contact);
  }
  set.intersection(rest.begin(), rest.end());
  cgal_region out;
  std::vector<polygon_with_holes> result;
  set.polygons_with_holes(std::back_inserter(result));
  if (result.empty()) return out;
  // The intersection of convex sets is convex: one polygon without holes.
  const polygon& boundary = result.front().outer_boundary();
  out.nonempty = true;
  for (auto v = boundary.vertices_begin(); v != boundary.vertices_end(); ++v)
    out.vertices.push_back({CGAL::to_double(v->x()) - moved[0], CGAL::to_double(v->y()) - moved[1]});
  return out;
}

std::array<std::array<int, 3>, 3> cgal_criterion_counts(const prepared& pr) {
  const auto c = cones(pr);
  std::array<std::array<int, 3>, 3> counts{};
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    std::vector<point> pts;
    auto add = [&](const point& p) {
      for (const point& q : pts)
        if (q == p) return;
      pts.push_back(p);
    };
    for (const vec& a : {c[i].minus, c[i].plus})
      for (const vec& b : {c[j].minus, c[j].plus}) {
        const kernel::Ray_2 ra(c[i].apex, a), rb(c[j].apex, b);
        const auto x = CGAL::intersection(ra, rb);
        if (!x) continue;
        if (const point* p = boost::get<point>(&*x)) {
          add(*p);
        } else if (const auto* s = boost::get<kernel::Segment_2>(&*x)) {
          add(s->source());
          add(s->target());
        } else if (const auto* r = boost::get<kernel::Ray_2>(&*x)) {
          add(r->source());
        }
      }
    for (const point& p : pts) ++counts[i][static_cast<int>(locate(c[k], p))];
  }
  return counts;
}

}  // namespace concur::detail
