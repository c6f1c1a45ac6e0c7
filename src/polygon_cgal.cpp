// The one translation unit with CGAL's Boolean set operations (slow to
// compile): the concurrent polygon by Boolean intersection over the sweep's
// kernel (sweep_kernel.hpp), and the criterion recomputed with CGAL
// predicates for the tests.
#include "cgal_core_quiet.hpp"  // first: CORE writes no file and ends no process

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Polygon_set_2.h>

#include <algorithm>
#include <cfenv>
#include <climits>
#include <cmath>
#include <iterator>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "cgal_reference.hpp"
#include "concur/criterion.hpp"
#include "exact/dw_frame.hpp"
#include "exact/rounding.hpp"
#include "polygon_cgal.hpp"
#include "sweep_kernel.hpp"

namespace concur::detail {
namespace {

using sweep::approximate_kernel;
using sweep::e2a;
using sweep::current_sweep;
using sweep::exact_kernel;
using sweep::ft;
using sweep::kernel;
using sweep::lazy_base;
using sweep::point;
using sweep::polygon;
using sweep::polygon_with_holes;
using sweep::sweep_balls;
using sweep::sweep_scope;
using sweep::vec;
using sweep::wide;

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

/// A clipping vertex a + lambda (s + side sqrt(d) w) (side 0: the apex a) as
/// one lazy point: its interval approximation concur's own, kept when an
/// exact evaluation reaches it.  Built with Construct_point_2 from two lazy
/// numbers, the point refreshed its approximation from CORE (To_interval,
/// 53 bits of each coordinate, about a fifth of the near corpus's time in
/// the sweep) every time a line through it was evaluated exactly; the
/// interval it had is an enclosure already, a few ulps wide.
struct clip_vertex final : public CGAL::Lazy_rep<approximate_kernel::Point_2, exact_kernel::Point_2, e2a> {
  clip_vertex(std::shared_ptr<const clip_inputs> in, int side, double lambda,
              const approximate_kernel::Point_2& approx)
      : Lazy_rep(approx), in_(std::move(in)), side_(side), lambda_(lambda) {
    this->set_depth(0);
  }
  void update_exact() const override {
    const clip_inputs& in = *in_;
    std::array<CORE::Expr, 2> xy = {core_of(in.a[0]), core_of(in.a[1])};
    if (side_ != 0) {
      const CORE::Expr root = CORE::sqrt(core_of(in.d)), lambda(lambda_);
      for (std::size_t c = 0; c < 2; ++c) {
        const CORE::Expr rw = root * core_of(in.w[c]), s = core_of(in.s[c]);
        xy[c] = xy[c] + lambda * (side_ > 0 ? s + rw : s - rw);
      }
    }
    auto* pet = new Indirect(exact_kernel::Point_2(xy[0], xy[1]));
    this->keep_at(pet);
    this->set_ptr(pet);
  }

 private:
  std::shared_ptr<const clip_inputs> in_;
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
  polygon p;
  for (const int side : {0, -1, +1}) {  // counter-clockwise: cross(d-, d+) > 0
    const approximate_kernel::Point_2 approx =
        side == 0 ? approximate_kernel::Point_2(a_i[0], a_i[1])
                  : approximate_kernel::Point_2(ends[side > 0 ? 1 : 0][0], ends[side > 0 ? 1 : 0][1]);
    p.push_back(point(kernel::Point_2::Rep(new clip_vertex(shared, side, lambda, approx))));
  }
  // The vertices' balls for the sweep's meeting points: the apex moved by
  // the offset (exact doubles), then lambda (a power of two) times d-+.
  const dw_setup* dw = pr.dw_frame();  // the frame's balls; the map to the object frame is not needed
  if (current_sweep && dw) {
    const nearest_rounding nearest;
    const std::array<double, 2> moved = o.approx();
    const vec2<dw_ball>& r = dw->f.apex[i];
    const vec2<dw_ball> apex{r.x + dw_exact(moved[0]), r.y + dw_exact(moved[1])};
    for (int k = 0; k < 3; ++k) {
      vec2<dw_ball> b = apex;
      if (k > 0) {
        const vec2<dw_ball>& d = dw->f.dir[i][k == 1 ? minus : plus];
        b = {apex.x + dw_exact(lambda) * d.x, apex.y + dw_exact(lambda) * d.y};
      }
      current_sweep->points.push_back({p[k], b, {}});
    }
  }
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
  sweep_balls balls;
  const sweep_scope scope(balls);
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

meeting_point_check check_meeting_points(const prepared& pr, const std::array<double, 3>& lambda, int rounding,
                                         bool predicates) {
  using interval = CGAL::Interval_nt<false>;
  struct record {
    interval x, y, cx, cy;
    kernel::Point_2 p;
  };
  std::vector<record> records;
  struct comparison {
    point p, q;
    CGAL::Comparison_result got;
  };
  struct orientation {
    point p, q, r;
    CGAL::Orientation got;
  };
  std::vector<comparison> compared;
  std::vector<orientation> oriented;
  int out_compared = 0, out_by_balls = 0, out_oriented = 0, out_oriented_by_balls = 0;
  std::vector<std::pair<point, vec2<dw_ball>>> points;
  std::vector<std::array<point, 2>> line_points;  // each line's two clipping vertices
  {
    const int old = std::fegetround();
    std::fesetround(rounding);
    const frame_offset o = offset_of(pr);
    sweep_balls balls;
    const sweep_scope scope(balls);
    const kernel k;
    std::vector<kernel::Line_2> lines;
    for (int i = 0; i < 3; ++i) {
      const polygon t = clip_triangle(pr, o, i, lambda[static_cast<std::size_t>(i)]);
      for (std::size_t e = 0; e < 3; ++e) {
        lines.push_back(k.construct_line_2_object()(t[e], t[(e + 1) % 3]));
        line_points.push_back({t[e], t[(e + 1) % 3]});
      }
    }
    for (std::size_t a = 0; a < lines.size(); ++a)
      for (std::size_t b = a + 1; b < lines.size(); ++b) {
        const auto r = k.intersect_2_object()(lines[a], lines[b]);
        const auto c = lazy_base::Intersect_2()(lines[a], lines[b]);
        const point* p = r ? boost::get<point>(&*r) : nullptr;
        const point* q = c ? boost::get<point>(&*c) : nullptr;
        if (p && q) records.push_back({p->approx().x(), p->approx().y(), q->approx().x(), q->approx().y(), *p});
      }
    if (predicates)
      for (const sweep_balls::entry& e : balls.points) points.push_back({e.p, *balls.ball(e.p)});
    // The predicates, in the rounding mode under test and with the balls
    // in scope, as the sweep calls them.
    for (std::size_t a = 0; a < points.size(); ++a)
      for (std::size_t b = a + 1; b < points.size(); ++b) {
        const point &p = points[a].first, &q = points[b].first;
        bool filtered;
        {
          const CGAL::Protect_FPU_rounding<true> upward;
          filtered = CGAL::is_certain(approximate_kernel::Compare_xy_2()(CGAL::approx(p), CGAL::approx(q)));
        }
        const CGAL::Comparison_result got = k.compare_xy_2_object()(p, q);
        ++out_compared;
        if (!filtered) {
          const nearest_rounding nearest;
          out_by_balls += sweep::compare_xy_by_balls(points[a].second, points[b].second).has_value();
        }
        compared.push_back({p, q, got});
      }
    if (!predicates) line_points.clear();
    for (const auto& [p, q] : line_points)
      for (const auto& [r, rb] : points) {
        if (r.identical(p) || r.identical(q)) continue;
        bool filtered;
        {
          const CGAL::Protect_FPU_rounding<true> upward;
          filtered =
              CGAL::is_certain(approximate_kernel::Orientation_2()(CGAL::approx(p), CGAL::approx(q), CGAL::approx(r)));
        }
        const CGAL::Orientation got = k.orientation_2_object()(p, q, r);
        ++out_oriented;
        if (!filtered) {
          const vec2<dw_ball>*bp = balls.ball(p), *bq = balls.ball(q);
          const nearest_rounding nearest;
          out_oriented_by_balls += bp && bq && sweep::orientation_by_balls(*bp, *bq, rb).has_value();
        }
        oriented.push_back({p, q, r, got});
      }
    std::fesetround(old);
  }
  const CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);  // CORE's filters assume it
  auto holds = [](const interval& i, const CORE::Expr& x) { return CORE::Expr(i.inf()) <= x && x <= CORE::Expr(i.sup()); };
  auto tight = [](const interval& i) {
    double t = i.inf();
    for (int k = 0; k < 4; ++k) t = std::nextafter(t, HUGE_VAL);
    return i.sup() <= t;
  };
  auto inside = [](const interval& i, const interval& j) { return j.inf() <= i.inf() && i.sup() <= j.sup(); };
  auto strictly = [](const interval& i, const interval& j) { return j.inf() < i.inf() || i.sup() < j.sup(); };
  meeting_point_check out;
  out.compared = out_compared;
  out.compared_by_balls = out_by_balls;
  out.oriented = out_oriented;
  out.oriented_by_balls = out_oriented_by_balls;
  for (const auto& c : compared)
    out.compared_right += exact_kernel::Compare_xy_2()(CGAL::exact(c.p), CGAL::exact(c.q)) == c.got;
  for (const auto& o : oriented)
    out.oriented_right += exact_kernel::Orientation_2()(CGAL::exact(o.p), CGAL::exact(o.q), CGAL::exact(o.r)) == o.got;
  for (const record& r : records) {
    const exact_kernel::Point_2& e = CGAL::exact(r.p);
    ++out.pairs;
    out.enclosing += holds(r.x, e.x()) && holds(r.y, e.y());
    out.cgal_enclosing += holds(r.cx, e.x()) && holds(r.cy, e.y());
    out.tight += tight(r.x) && tight(r.y);
    out.cgal_tight += tight(r.cx) && tight(r.cy);
    out.narrower += strictly(r.x, r.cx) || strictly(r.y, r.cy);
    if (wide(r.cx) || wide(r.cy)) {
      ++out.wide;
      out.wide_tight += tight(r.x) && tight(r.y);
    }
    out.wider += !(inside(r.x, r.cx) && inside(r.y, r.cy));
  }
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
