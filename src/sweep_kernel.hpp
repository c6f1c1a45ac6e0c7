#pragma once
/// @file sweep_kernel.hpp
/// The Boolean polygon's sweep kernel: CGAL's lazy sqrt kernel with its
/// lines, meeting points, Compare_xy_2 and Orientation_2 replaced, and the
/// sweep's double-word balls (docs/polygon.md, "The sweep's kernel").
/// Included only by src/polygon_cgal.cpp, after src/cgal_core_quiet.hpp:
/// it includes CORE, and the sweep it serves compiles in that one
/// translation unit.

#ifndef _CORE_COREAUX_H_
#error "include cgal_core_quiet.hpp before sweep_kernel.hpp (it includes CGAL's CORE)"
#endif

#include <CGAL/Exact_predicates_exact_constructions_kernel_with_sqrt.h>
#include <CGAL/Lazy_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "cgal_core_report.hpp"
#include "exact/dw_frame.hpp"
#include "exact/rounding.hpp"

namespace concur::detail::sweep {
// Internal linkage, as when these lived in src/polygon_cgal.cpp's unnamed
// namespace: this header has that one includer, and the compiler then
// inlines the functors into the sweep and reaches current_sweep without
// a TLS wrapper (external linkage cost the sweep 3-5%).
namespace {

// The sqrt kernel (Simple_cartesian<CORE::Expr> in CGAL 5.5) made lazy: every
// construction carries an interval approximation and predicates are filtered,
// so CORE's exact evaluation only runs when an interval cannot decide.
using exact_kernel = CGAL::Exact_predicates_exact_constructions_kernel_with_sqrt;
using approximate_kernel = CGAL::Simple_cartesian<CGAL::Interval_nt_advanced>;
using e2a = CGAL::Cartesian_converter<exact_kernel, approximate_kernel>;
struct kernel;
using lazy_base = CGAL::Lazy_kernel_base<exact_kernel, approximate_kernel, e2a, kernel>;
struct sweep_balls;

/// CGAL's lazy sqrt kernel (CGAL::Lazy_kernel<exact_kernel>, the same three
/// parts) with four functors replaced (docs/polygon.md, "The sweep's
/// kernel"; the clipping vertices, src/polygon_cgal.cpp's clip_vertex, are
/// the fifth change): lines, meeting points, Compare_xy_2 and Orientation_2.
///
/// A line through two points keeps its interval approximation when it is
/// evaluated exactly.  The segment traits
/// build one line per input edge from its two ends and intersect the lines;
/// an intersection point's exact evaluation evaluated its two lines, and
/// each then refreshed its approximation from CORE (To_interval of the three
/// coefficients: CORE's sign and 53-bit approximation of each, about a
/// third of the near corpus's time after the clipping vertices kept theirs).
/// The kept interval is the one the line was built with from its points'
/// intervals, an enclosure still; every later construction from the line
/// sees the approximation it would have seen had the line never been
/// evaluated, so the sweep's filters decide as often as before the line
/// was first evaluated.
struct kernel : public CGAL::Type_equality_wrapper<lazy_base, kernel> {
  class line_through final : public CGAL::Lazy_rep<approximate_kernel::Line_2, exact_kernel::Line_2, e2a> {
   public:
    line_through(const approximate_kernel::Line_2& approx, const Point_2& p, const Point_2& q)
        : Lazy_rep(approx), p_(p), q_(q) {
      this->set_depth(static_cast<int>(std::max(CGAL::depth(p), CGAL::depth(q))) + 1);
    }
    void update_exact() const override {
      auto* pet = new Indirect(exact_kernel::Construct_line_2()(CGAL::exact(p_), CGAL::exact(q_)));
      this->keep_at(pet);
      this->set_ptr(pet);
      if (CGAL::is_currently_single_threaded()) p_ = q_ = Point_2();  // the DAG pruned, as CGAL's nodes do
    }

   private:
    mutable Point_2 p_, q_;
  };
  struct Construct_line_2 : public lazy_base::Construct_line_2 {
    using lazy_base::Construct_line_2::operator();
    Line_2 operator()(const Point_2& p, const Point_2& q) const;
    Line_2 through(const Point_2& p, const Point_2& q) const {
      {
        const CGAL::Protect_FPU_rounding<true> upward;  // as the lazy construction computes it
        try {
          return Line_2(lazy_base::Line_2(
              new line_through(approximate_kernel::Construct_line_2()(CGAL::approx(p), CGAL::approx(q)), p, q)));
        } catch (CGAL::Uncertain_conversion_exception&) {
          // The intervals cannot tell whether the line is horizontal or
          // vertical (CGAL's line_from_pointsC2 treats those apart): CGAL's
          // own construction, which then builds the line exactly.
        }
      }
      return lazy_base::Construct_line_2::operator()(p, q);
    }
  };
  Construct_line_2 construct_line_2_object() const { return {}; }
  /// Two lines' meeting point with its interval from the double-word balls
  /// of the four clipping vertices the lines pass through (sweep_balls):
  /// a few ulps wide where the intervals of CGAL's construction from the
  /// lines' intervals are as wide as the lines are ill-conditioned.  On
  /// near ties the sweep compares meeting points 2^-47 apart, which those
  /// intervals could not separate, and each such comparison evaluated both
  /// points in CORE.  Both intervals enclose the point: the approximation
  /// is their intersection.
  struct Intersect_2 : public lazy_base::Intersect_2 {
    using lazy_base::Intersect_2::operator();
    boost::optional<boost::variant<Point_2, Line_2>> operator()(const Line_2& a, const Line_2& b) const;
    /// The meeting point from the balls, when both lines have theirs, the
    /// intervals show one meeting point, and the ball overlaps CGAL's
    /// interval; otherwise none (CGAL's own construction is then used).
    static std::optional<Point_2> from_balls(const Line_2& a, const Line_2& b);
  };
  Intersect_2 intersect_2_object() const { return {}; }
  /// A point against itself is EQUAL without evaluating it: the sweep meets
  /// the same two lines again after splitting their curves, and gets the
  /// same point back (sweep_balls::meetings), which CGAL's interval filter
  /// cannot tell equal.  Otherwise CGAL's filter, then the two points'
  /// balls (when both have one), then CORE.
  struct Compare_xy_2 : public lazy_base::Compare_xy_2 {
    using lazy_base::Compare_xy_2::operator();
    CGAL::Comparison_result operator()(const Point_2& p, const Point_2& q) const;
  };
  Compare_xy_2 compare_xy_2_object() const { return {}; }
  /// Likewise the orientation of three points: the filter, then the balls,
  /// then CORE.
  struct Orientation_2 : public lazy_base::Orientation_2 {
    using lazy_base::Orientation_2::operator();
    CGAL::Orientation operator()(const Point_2& p, const Point_2& q, const Point_2& r) const;
  };
  Orientation_2 orientation_2_object() const { return {}; }
};
using ft = kernel::FT;  // Lazy_exact_nt<CORE::Expr>
using point = kernel::Point_2;
using vec = kernel::Vector_2;
using polygon = CGAL::Polygon_2<kernel>;
using polygon_with_holes = CGAL::Polygon_with_holes_2<kernel>;

/// One sweep's double-word balls (one thread's, set by polygon_cgal.cpp's
/// cgal_intersection, filled by its clip_triangle and by Intersect_2):
/// the coordinates of each clipping vertex and of each meeting point given
/// an interval from them, and the two points of each line built through two
/// points with balls.  The entries hold their handles, so no rep they name
/// is freed, and no address reused, while the sweep runs.  The segment
/// traits build one line per input edge (at most 12: three clipping
/// triangles and the contact triangle) and keep it when they split a
/// curve, so a sweep has at most 66 meetings: the linear lookups are
/// bounded by a constant.
struct sweep_balls {
  /// A point's ball, or, for a meeting point whose interval was narrow
  /// enough already, its two lines' points to compute it from when asked.
  struct entry {
    point p;
    mutable std::optional<vec2<dw_ball>> b;
    std::array<std::array<vec2<dw_ball>, 2>, 2> lines{};
  };
  std::vector<entry> points;
  std::vector<std::pair<kernel::Line_2, std::array<vec2<dw_ball>, 2>>> lines;
  /// The meeting points given so far, by their pair of lines.
  std::vector<std::pair<std::array<kernel::Line_2, 2>, point>> meetings;
  const vec2<dw_ball>* ball(const point& p) const;
  const std::array<vec2<dw_ball>, 2>* line(const kernel::Line_2& l) const {
    for (const auto& e : lines)
      if (e.first.identical(l)) return &e.second;
    return nullptr;
  }
};
thread_local sweep_balls* current_sweep = nullptr;

/// Sets current_sweep for one sweep.
class sweep_scope {
 public:
  explicit sweep_scope(sweep_balls& b) : old_(current_sweep) { current_sweep = &b; }
  ~sweep_scope() { current_sweep = old_; }
  sweep_scope(const sweep_scope&) = delete;
  sweep_scope& operator=(const sweep_scope&) = delete;

 private:
  sweep_balls* old_;
};

kernel::Line_2 kernel::Construct_line_2::operator()(const Point_2& p, const Point_2& q) const {
  Line_2 l = through(p, q);
  if (current_sweep) {
    const vec2<dw_ball>*bp = current_sweep->ball(p), *bq = current_sweep->ball(q);
    if (bp && bq) current_sweep->lines.push_back({l, {*bp, *bq}});
  }
  return l;
}

/// The meeting point of two lines as a lazy point whose approximation is
/// kept when it is evaluated exactly (CORE's intersection of the exact
/// lines); the approximation is a few ulps wide already.
class line_meet final : public CGAL::Lazy_rep<approximate_kernel::Point_2, exact_kernel::Point_2, e2a> {
 public:
  line_meet(const approximate_kernel::Point_2& approx, const kernel::Line_2& a, const kernel::Line_2& b)
      : Lazy_rep(approx), a_(a), b_(b) {
    this->set_depth(static_cast<int>(std::max(CGAL::depth(a), CGAL::depth(b))) + 1);
  }
  void update_exact() const override {
    const auto r = CGAL::intersection(CGAL::exact(a_), CGAL::exact(b_));
    const exact_kernel::Point_2* m = r ? boost::get<exact_kernel::Point_2>(&*r) : nullptr;
    // The intervals showed the lines' determinant away from 0, so the exact
    // lines meet in one point.
    if (!m) throw cgal_core_failure("concur: lines whose determinant's interval excludes 0 do not meet in a point");
    auto* pet = new Indirect(*m);
    this->keep_at(pet);
    this->set_ptr(pet);
    if (CGAL::is_currently_single_threaded()) a_ = b_ = kernel::Line_2();
  }

 private:
  mutable kernel::Line_2 a_, b_;
};

/// The meeting point of the lines P0 P1 and Q0 Q1, in balls: P0 + t (P1 - P0)
/// with t = cross(Q0 - P0, Q1 - Q0) / cross(P1 - P0, Q1 - Q0).  Rounding:
/// to nearest (dw_ball.hpp's).
vec2<dw_ball> meet(const std::array<vec2<dw_ball>, 2>& p, const std::array<vec2<dw_ball>, 2>& q) {
  const dw_ball dpx = p[1].x - p[0].x, dpy = p[1].y - p[0].y, dqx = q[1].x - q[0].x, dqy = q[1].y - q[0].y;
  const dw_ball ex = q[0].x - p[0].x, ey = q[0].y - p[0].y;
  const dw_ball t = (ex * dqy - ey * dqx) / (dpx * dqy - dpy * dqx);
  return {p[0].x + t * dpx, p[0].y + t * dpy};
}

const vec2<dw_ball>* sweep_balls::ball(const point& p) const {
  for (const entry& v : points)
    if (v.p.identical(p)) {
      if (!v.b) {
        const nearest_rounding nearest;
        v.b = meet(v.lines[0], v.lines[1]);
      }
      return &*v.b;
    }
  return nullptr;
}

/// i narrowed to the ball b (both enclose the same real): false when the
/// ball is not finite or the two do not overlap (neither is then trusted
/// beyond the other; the caller keeps CGAL's construction).  Rounding:
/// upward (Interval_nt<false>'s).
bool narrow(CGAL::Interval_nt<false>& i, const dw_ball& b) {
  if (!b.finite()) return false;
  const CGAL::Interval_nt<false> in_ball =
      CGAL::Interval_nt<false>(b.hi) + CGAL::Interval_nt<false>(b.lo) + CGAL::Interval_nt<false>(-b.r, b.r);
  const double lo = std::max(i.inf(), in_ball.inf()), hi = std::min(i.sup(), in_ball.sup());
  if (!(lo <= hi)) return false;
  i = CGAL::Interval_nt<false>(lo, hi);
  return true;
}

/// Whether an interval is wider than 2^-40 of its magnitude: a meeting
/// point's balls are computed at once for such (its interval narrowed),
/// for others when a predicate asks (docs/polygon.md).  Rounding: upward.
bool wide(const CGAL::Interval_nt<false>& i) {
  return !(i.sup() - i.inf() <= 0x1p-40 * std::max(std::fabs(i.inf()), std::fabs(i.sup())));
}

/// The sign of a - b where the balls show it, as a comparison.
std::optional<CGAL::Comparison_result> compare_balls(const dw_ball& a, const dw_ball& b) {
  bool known = false;
  const int s = dw_sign(a - b, known);
  if (!known) return std::nullopt;
  return s < 0 ? CGAL::SMALLER : s > 0 ? CGAL::LARGER : CGAL::EQUAL;
}

/// Compare_xy_2 of two points by their balls, where the balls show it.  The
/// balls carry about 100 bits where the intervals have 53 (two meeting
/// points of a near tie share their x interval).  Rounding: to nearest.
/// Inlined into the functor, as its lambda was: called from two places
/// (the functor and the test hook), GCC left it out of line and the sweep
/// ran about 2% slower.
[[gnu::always_inline]] inline std::optional<CGAL::Comparison_result> compare_xy_by_balls(const vec2<dw_ball>& a,
                                                                                          const vec2<dw_ball>& b) {
  const std::optional<CGAL::Comparison_result> x = compare_balls(a.x, b.x);
  if (x && *x == CGAL::EQUAL) return compare_balls(a.y, b.y);
  return x;
}

/// Orientation_2 of three points by their balls (the sign of (b - a) x
/// (c - a)), where the balls show it.  Rounding: to nearest.  Inlined, as
/// above.
[[gnu::always_inline]] inline std::optional<CGAL::Orientation> orientation_by_balls(const vec2<dw_ball>& a,
                                                                                    const vec2<dw_ball>& b,
                                                                                    const vec2<dw_ball>& c) {
  const std::optional<CGAL::Comparison_result> s = compare_balls((b.x - a.x) * (c.y - a.y), (b.y - a.y) * (c.x - a.x));
  if (!s) return std::nullopt;
  return *s == CGAL::LARGER ? CGAL::LEFT_TURN : *s == CGAL::SMALLER ? CGAL::RIGHT_TURN : CGAL::COLLINEAR;
}

/// A predicate decided as the lazy kernel decides it, with one more stage:
/// CGAL's interval filter on the points' approximations (`approximate`),
/// then `by_balls` on their balls when every point has one (none:
/// undecided), then CGAL's exact predicate (`exact`, CORE).  `Upward`:
/// whether the filter computes (and needs rounding upward, which it sets
/// and restores); a filter that only compares the intervals' ends
/// (Compare_xy_2) decides the same in any rounding mode.
template <class Result, bool Upward, class Approximate, class ByBalls, class Exact, class... Points>
Result decide(const Approximate& approximate, const ByBalls& by_balls, const Exact& exact, const Points&... p) {
  {
    std::optional<CGAL::Protect_FPU_rounding<true>> upward;  // the lazy kernel's filter, first
    if constexpr (Upward) upward.emplace();
    const CGAL::Uncertain<Result> r = approximate(CGAL::approx(p)...);
    if (CGAL::is_certain(r)) return CGAL::get_certain(r);
  }
  if (current_sweep) {
    const std::array<const vec2<dw_ball>*, sizeof...(Points)> b = {current_sweep->ball(p)...};
    if (std::all_of(b.begin(), b.end(), [](const vec2<dw_ball>* x) { return x != nullptr; })) {
      const nearest_rounding nearest;
      const std::optional<Result> r = std::apply([&](const auto*... x) { return by_balls(*x...); }, b);
      if (r) return *r;
    }
  }
  return exact(p...);
}

CGAL::Comparison_result kernel::Compare_xy_2::operator()(const Point_2& p, const Point_2& q) const {
  if (p.identical(q)) return CGAL::EQUAL;
  // The filter compares the coordinates' intervals end to end
  // (compare_lexicographically_xyC2 on Interval_nt: no arithmetic), so it
  // needs no rounding mode, whose switch and restore cost more than it.
  return decide<CGAL::Comparison_result, false>(approximate_kernel::Compare_xy_2(), compare_xy_by_balls,
                                         [this](const Point_2& a, const Point_2& b) {
                                           return lazy_base::Compare_xy_2::operator()(a, b);
                                         },
                                         p, q);
}

CGAL::Orientation kernel::Orientation_2::operator()(const Point_2& p, const Point_2& q,
                                                           const Point_2& r) const {
  return decide<CGAL::Orientation, true>(approximate_kernel::Orientation_2(), orientation_by_balls,
                                   [this](const Point_2& a, const Point_2& b, const Point_2& c) {
                                     return lazy_base::Orientation_2::operator()(a, b, c);
                                   },
                                   p, q, r);
}

std::optional<kernel::Point_2> kernel::Intersect_2::from_balls(const Line_2& a, const Line_2& b) {
  const auto* la = current_sweep ? current_sweep->line(a) : nullptr;
  const auto* lb = current_sweep ? current_sweep->line(b) : nullptr;
  if (!la || !lb) return std::nullopt;
  for (const auto& [ab, p] : current_sweep->meetings)
    if ((ab[0].identical(a) && ab[1].identical(b)) || (ab[0].identical(b) && ab[1].identical(a))) return p;
  const CGAL::Protect_FPU_rounding<true> upward;  // as the lazy construction computes it
  try {
    const auto r = CGAL::intersection(CGAL::approx(a), CGAL::approx(b));
    const approximate_kernel::Point_2* ap = r ? boost::get<approximate_kernel::Point_2>(&*r) : nullptr;
    if (!ap) return std::nullopt;
    CGAL::Interval_nt<false> x = ap->x(), y = ap->y();
    sweep_balls::entry e{Point_2(), std::nullopt, {*la, *lb}};
    if (wide(x) || wide(y)) {
      {
        const nearest_rounding nearest;
        e.b = meet(*la, *lb);
      }
      if (!narrow(x, e.b->x) || !narrow(y, e.b->y)) return std::nullopt;
    }
    e.p = Point_2(lazy_base::Point_2(new line_meet(approximate_kernel::Point_2(x, y), a, b)));
    current_sweep->meetings.push_back({{a, b}, e.p});
    current_sweep->points.push_back(std::move(e));
    return current_sweep->points.back().p;
  } catch (CGAL::Uncertain_conversion_exception&) {
    return std::nullopt;  // the intervals cannot tell whether the lines meet in one point
  }
}

boost::optional<boost::variant<kernel::Point_2, kernel::Line_2>> kernel::Intersect_2::operator()(
    const Line_2& a, const Line_2& b) const {
  if (const std::optional<Point_2> p = from_balls(a, b)) return boost::variant<Point_2, Line_2>(*p);
  return lazy_base::Intersect_2::operator()(a, b);
}

}  // namespace
}  // namespace concur::detail::sweep
