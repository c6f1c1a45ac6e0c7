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
#include <memory>
#include <utility>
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

/// z 2^e.
struct dyadic {
  mpz_class z;
  long e = 0;
};

CORE::Expr core_of(const dyadic& x) { return CORE::Expr(CORE::BigFloat(CORE::BigInt(x.z.get_mpz_t()), x.e)); }

CGAL::Interval_nt<false> interval_of(const dyadic& x) {
  const CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);  // enclose's rounding
  const std::pair<double, double> i = enclose(x.z, x.e);
  return {i.first, i.second};
}

/// A lazy constant z 2^e: its interval from concur's enclosure (field.hpp,
/// as tight as CORE's), its CORE value, an error-free BigFloat, built only
/// when an exact evaluation asks for it (most grasps never do).  The reps
/// here follow CGAL 5.5's own constants (Lazy_exact_Cst in
/// CGAL/Lazy_exact_nt.h).
struct dyadic_number final : public CGAL::Lazy_exact_nt_rep<CORE::Expr> {
  explicit dyadic_number(dyadic a) : Lazy_exact_nt_rep(interval_of(a)), a_(std::move(a)) {}
  void update_exact() const override {
    auto* pet = new Indirect(core_of(a_));
    this->keep_at(pet);
    this->set_ptr(pet);
  }

 private:
  dyadic a_;
};

/// z * 2^e, exactly.
ft scaled(const mpz_class& z, long e) { return ft(new dyadic_number(dyadic{z, e})); }

/// Where the cones are moved to: (11/16, 13/16) 2^t, 2^t at least the
/// apexes' largest coordinate.  The frame puts C1 at the origin and C2 on
/// the x axis, so that many of the sweep's points had a
/// coordinate exactly 0 or next to it, whose interval CORE can only give
/// after proving its sign (root bounds): translated, the Boolean
/// intersection is the same set moved, and such coordinates are rare.
struct frame_offset {
  std::array<long, 2> numerator = {11, 13};
  long t = 0;  // the offset is numerator 2^t
  std::array<double, 2> approx() const {
    return {std::ldexp(static_cast<double>(numerator[0]), static_cast<int>(t)),
            std::ldexp(static_cast<double>(numerator[1]), static_cast<int>(t))};
  }
};

frame_offset offset_of(const prepared& pr) {
  frame_offset o;
  for (int i = 0; i < 3; ++i)
    for (const mpz_class& z : pr.data().apex(i))
      if (sgn(z) != 0) o.t = std::max(o.t, static_cast<long>(mpz_sizeinbase(z.get_mpz_t(), 2)));
  o.t -= pr.apex_exponent() + 4;  // the numerators 11 and 13 are below 2^4
  return o;
}

/// Contact i's apex moved by the offset, coordinate c, as one dyadic.
dyadic moved_apex(const prepared& pr, const frame_offset& o, int i, int c) {
  const long ea = -pr.apex_exponent(), e = std::min(ea, o.t);
  mpz_class z = pr.data().apex(i)[static_cast<std::size_t>(c)], add = o.numerator[static_cast<std::size_t>(c)];
  mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<mp_bitcnt_t>(ea - e));
  mpz_mul_2exp(add.get_mpz_t(), add.get_mpz_t(), static_cast<mp_bitcnt_t>(o.t - e));
  return {z + add, e};
}

/// The sectors as CGAL cones: apex and the two boundary directions, in the
/// interval frame's power-of-two scaling (so that every approximation the lazy
/// kernel keeps is finite), moved by the offset: cgal_criterion_counts' (the
/// Boolean polygon builds its clipping triangles itself, below).
struct cone {
  point apex;
  vec minus, plus;
};

std::array<cone, 3> cones(const prepared& pr) {
  const frame_offset o = offset_of(pr);
  std::array<cone, 3> c;
  for (int i = 0; i < 3; ++i) {
    const sector_exact& s = pr.data().exact_sector(i);  // with its integer data
    const long g = pr.data().direction_exponent(i), h = pr.data().radicand_exponent(i);
    const ft root = CGAL::sqrt(scaled(s.d, -2 * h));
    const vec sv(scaled(s.s[0], -g), scaled(s.s[1], -g)), wv(scaled(s.w[0], h - g), scaled(s.w[1], h - g));
    c[i] = {point(ft(new dyadic_number(moved_apex(pr, o, i, 0))), ft(new dyadic_number(moved_apex(pr, o, i, 1)))),
            sv - root * wv, sv + root * wv};
  }
  return c;
}

/// One sector's numbers for its clipping triangle, shared by the lazy
/// numbers of its vertices: the moved apex a, S, W and D.
struct clip_inputs {
  std::array<dyadic, 2> a, s, w;
  dyadic d;
};

/// A clipping vertex's coordinate c, a + lambda (s + side sqrt(d) w), as one
/// lazy number: where CGAL's DAG of the expression had a node per
/// operation, each of which costs a std::call_once and a conversion of its
/// CORE value back to an interval when an exact evaluation reaches it.  Its
/// interval is kept then (an enclosure still).
struct clip_coordinate final : public CGAL::Lazy_exact_nt_rep<CORE::Expr> {
  clip_coordinate(std::shared_ptr<const clip_inputs> in, int c, int side, double lambda,
                  const CGAL::Interval_nt<false>& i)
      : Lazy_exact_nt_rep(i), in_(std::move(in)), c_(static_cast<std::size_t>(c)), side_(side), lambda_(lambda) {}
  void update_exact() const override {
    const clip_inputs& in = *in_;
    const CORE::Expr root = CORE::sqrt(core_of(in.d)) * core_of(in.w[c_]), s = core_of(in.s[c_]);
    auto* pet = new Indirect(core_of(in.a[c_]) + CORE::Expr(lambda_) * (side_ > 0 ? s + root : s - root));
    this->keep_at(pet);
    this->set_ptr(pet);
  }

 private:
  std::shared_ptr<const clip_inputs> in_;
  std::size_t c_;
  int side_;
  double lambda_;
};

/// Sector i clipped to the triangle (r_i, r_i + lambda d-, r_i + lambda d+).
polygon clip_triangle(const prepared& pr, const frame_offset& o, int i, double lambda) {
  const sector_exact& se = pr.data().exact_sector(i);
  const long g = pr.data().direction_exponent(i), h = pr.data().radicand_exponent(i);
  auto in = std::make_shared<clip_inputs>();
  in->d = {se.d, -2 * h};
  const CGAL::Interval_nt<false> d_i = interval_of(in->d);
  std::array<CGAL::Interval_nt<false>, 2> a_i, s_i, w_i;
  for (std::size_t c = 0; c < 2; ++c) {
    in->a[c] = moved_apex(pr, o, i, static_cast<int>(c));
    in->s[c] = {se.s[c], -g};
    in->w[c] = {se.w[c], h - g};
    a_i[c] = interval_of(in->a[c]);
    s_i[c] = interval_of(in->s[c]);
    w_i[c] = interval_of(in->w[c]);
  }
  std::array<std::array<CGAL::Interval_nt<false>, 2>, 2> ends;  // [side][c]: a + lambda (s -+ sqrt(d) w)
  {
    // Interval_nt<false> needs the rounding mode upward (its sqrt leaves it
    // so): set here and restored.
    const CGAL::Protect_FPU_rounding<true> upward;
    const CGAL::Interval_nt<false> root = CGAL::sqrt(d_i);
    for (std::size_t c = 0; c < 2; ++c) {
      const CGAL::Interval_nt<false> root_w = root * w_i[c];
      ends[0][c] = a_i[c] + lambda * (s_i[c] - root_w);
      ends[1][c] = a_i[c] + lambda * (s_i[c] + root_w);
    }
  }
  std::shared_ptr<const clip_inputs> shared = std::move(in);
  auto coordinate = [&](std::size_t c, int side) {
    if (side == 0) return ft(new dyadic_number(shared->a[c]));
    return ft(new clip_coordinate(shared, static_cast<int>(c), side, lambda, ends[side > 0 ? 1 : 0][c]));
  };
  polygon p;
  for (const int side : {0, -1, +1})  // counter-clockwise: cross(d-, d+) > 0
    p.push_back(point(coordinate(0, side), coordinate(1, side)));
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
  const frame_offset o = offset_of(pr);
  const std::array<double, 2> moved = o.approx();
  // One sweep over all the clipped sectors (Polygon_set_2's multi-way
  // intersection): far cheaper than pairwise intersections, whose results
  // would feed constructed points into the next sweep.
  CGAL::Polygon_set_2<kernel> set;
  std::array<polygon, 3> clipped;
  for (int i = 0; i < 3; ++i) clipped[static_cast<std::size_t>(i)] = clip_triangle(pr, o, i, lambda[static_cast<std::size_t>(i)]);
  set.insert(clipped[0]);
  std::vector<polygon> rest = {clipped[1], clipped[2]};
  if (with_triangle) {
    polygon contact;
    for (int i = 0; i < 3; ++i) contact.push_back(clipped[static_cast<std::size_t>(i)][0]);  // the apexes, counter-clockwise by the choice of K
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
