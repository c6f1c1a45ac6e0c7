// Exact intersection of closed half-planes: the vertex enumeration behind
// both polygons (docs/polygon.md).
#include "halfplane.hpp"

#include <mpfr.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>

namespace concur::detail {

std::array<double, 2> approximate(const prepared& pr, const vertex& v) {
  homogeneous_point<interval> p;
  {
    const upward_rounding guard;
    p = point_of(pr.interval_frame(), v);
  }
  return approximate(pr, v, p);
}

std::array<double, 2> approximate(const prepared& pr, const vertex& v, const homogeneous_point<interval>& p) {
  std::array<double, 2> r;
  bool tight;
  {
    const upward_rounding guard;  // no switch inside intersect's scope
    const interval x = p.x / p.w, y = p.y / p.w;
    r = {midpoint(x), midpoint(y)};
    // Nearly parallel lines make the quotient's interval wide: then evaluate
    // the exact construction in high precision instead.
    tight = std::isfinite(r[0]) && std::isfinite(r[1]) &&
            x.sup() - x.inf() <= 1e-12 * (std::abs(r[0]) + std::abs(r[1]) + 1e-300) &&
            y.sup() - y.inf() <= 1e-12 * (std::abs(r[0]) + std::abs(r[1]) + 1e-300);
  }
  if (tight) return r;
  CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);  // MPFR below, maybe inside an upward_scope
  // The double-word balls (prepared::dw_point, shared with the area and the
  // printed vertices): when each quotient's ball shows its nearest double,
  // that is the quotient correctly rounded, as below.
  if (pr.dw()) {
    const vec2<dw_ball>& b = pr.dw_point(v);
    const std::optional<double> x = round_to_nearest(b.x), y = round_to_nearest(b.y);
    if (x && y) return {*x, *y};
  }
  if (pr.signs().ladder_pays()) {
    // The ladder's MPFR frame (the interval frame's scale, shared with the
    // signs): when both ends of a quotient round to one double, that double
    // is the quotient correctly rounded.
    if (const vec2<mp_interval>* m = pr.mp_point(v)) {
      const mp_interval &x = m->x, &y = m->y;
      const double xl = mpfr_get_d(x.lo(), MPFR_RNDN), xh = mpfr_get_d(x.hi(), MPFR_RNDN);
      const double yl = mpfr_get_d(y.lo(), MPFR_RNDN), yh = mpfr_get_d(y.hi(), MPFR_RNDN);
      if (xl == xh && yl == yh && std::isfinite(xl) && std::isfinite(yl)) return {xl, yl};
    }
  }
  const auto e = point_of(pr.exact_frame(), v);
  const long shift = -pr.apex_exponent();  // to the interval frame's scale
  return {approx_ratio(e.x, e.w, shift), approx_ratio(e.y, e.w, shift)};
}

const std::vector<hp_line>& sector_lines() {
  static const std::vector<hp_line> lines = [] {
    std::vector<hp_line> l;
    for (int i = 0; i < 3; ++i) {
      l.push_back({hp_line::sector_minus, i});
      l.push_back({hp_line::sector_plus, i});
    }
    return l;
  }();
  return lines;
}

const std::vector<hp_line>& sector_and_edge_lines() {
  static const std::vector<hp_line> lines = [] {
    auto l = sector_lines();
    for (int i = 0; i < 3; ++i) l.push_back({hp_line::edge, i});
    return l;
  }();
  return lines;
}

namespace {

using point_cache = std::unique_ptr<per_frame<homogeneous_point>>;

/// A vertex's point in each frame a sign needs, computed once into `cache`
/// (allocated on first use: most vertices never need one).
struct vertex_point {
  const vertex* v;
  point_cache* cache;
  template <class F>
  const homogeneous_point<F>& of(const frame<F>& f) const {
    if (!*cache) *cache = std::make_unique<per_frame<homogeneous_point>>();
    return (*cache)->template get<F>([&] { return point_of(f, *v); });
  }
};

using side_of_line = point_against_line<vertex_point>;

}  // namespace

region intersect(const prepared& pr, const std::vector<hp_line>& lines, bool may_be_unbounded, const region* inner) {
  const sign_oracle::upward_scope upward(pr.signs());  // lazily; approximate() sets its own mode for MPFR
  region out;
  tie_record tie;  // the signs the kind rests on
  const std::size_t n = lines.size();
  out.vertices.reserve(8);
  constexpr std::size_t most = 9;  // the quick values' arrays (T and T ∩ triangle have 6 and 9 lines)
  assert(n <= most);
  const bool quick_ok = pr.filter_ok();
  const frame<filtered>& ff = pr.filter_frame();
  // Each line's direction and constant cross(d_h, r_h), once, in the filter:
  // the quick values of point_against_line.
  std::array<vec2<filtered>, most> line_dir;
  std::array<filtered, most> line_const;
  if (quick_ok)
    for (std::size_t ih = 0; ih < n; ++ih) {
      line_dir[ih] = direction(ff, lines[ih]);
      line_const[ih] = cross(line_dir[ih], ff.apex[lines[ih].apex]);
    }
  // The same in intervals, for all lines at once when the filter leaves a
  // side open.
  std::optional<std::pair<std::array<vec2<interval>, most>, std::array<interval, most>>> interval_lines;
  auto interval_line = [&](std::size_t ih) -> std::pair<const vec2<interval>&, const interval&> {
    if (!interval_lines) {
      interval_lines.emplace();
      for (std::size_t t = 0; t < n; ++t) {
        interval_lines->first[t] = direction(pr.interval_frame(), lines[t]);
        interval_lines->second[t] = cross(interval_lines->first[t], pr.interval_frame().apex[lines[t].apex]);
      }
    }
    return {interval_lines->first[ih], interval_lines->second[ih]};
  };
  // The sign of point p against line ih: the expanded form on the lines'
  // shared data first (in the filter, then in intervals), then the full cascade.
  auto against = [&](std::size_t ih, const vertex_point& p, const homogeneous_point<filtered>& fp) __attribute__((always_inline)) {
    const side_of_line pred{lines[ih], &p};
    if (!quick_ok) return pr.sign(pred);
    return pr.sign(pred, side_of_line::expanded(line_dir[ih], line_const[ih], fp), [&] {
      const auto [dh, c] = interval_line(ih);
      return side_of_line::expanded(dh, c, p.of(pr.interval_frame()));
    });
  };
  // The vertices kept: their points in the filter (cheap distinctness
  // tests), and in the other frames once a sign needs them.
  std::vector<homogeneous_point<filtered>> kept_points;
  kept_points.reserve(8);
  std::vector<point_cache> kept;
  kept.reserve(8);
  // Apexes judged so far: 1 a vertex, -1 not (0 not yet).
  std::array<int, 3> apex_state{};
  // A vertex known to satisfy the non-edge lines: keep it if it satisfies the
  // edges too (see `inner`).  These signs repeat a decision made in `inner`:
  // they are not recorded.
  if (inner)
    for (const vertex& v : inner->vertices) {
      const int sign_w = v.apex >= 0 ? 1 : pr.sign(lines_orientation{v.a, v.b}).value;
      const homogeneous_point<filtered> fp = quick_ok ? point_of(ff, v) : homogeneous_point<filtered>{};
      point_cache v_cache;
      const vertex_point vp{&v, &v_cache};
      bool feasible = true;
      for (std::size_t ih = 0; ih < n && feasible; ++ih) {
        const hp_line& h = lines[ih];
        if (h.kind != hp_line::edge || (v.apex >= 0 && passes_through(h, v.apex))) continue;
        feasible = sign_w * against(ih, vp, fp).value >= 0;
      }
      if (v.apex >= 0) apex_state[static_cast<std::size_t>(v.apex)] = feasible ? 1 : -1;
      if (feasible) {  // distinct already; its approximation kept
        out.vertices.push_back(v);
        kept_points.push_back(fp);
        kept.push_back(std::move(v_cache));
      }
    }
  // Pairs of lines known to cross at a point already judged: bit j of
  // same_point[i] (i < j) set when both lines pass through the crossing of
  // another pair (that pair's lines, and those whose sign against the
  // crossing was an exact zero).  Their crossing is that point (the same
  // half-planes, so the same verdict, and a kept point is kept once), and
  // the zero already made the tie level exact, the worst: skipping them
  // changes nothing but the exact signs of lines concurrent at one point
  // (exactly degenerate grasps).  Every pair of the lines through it is
  // marked, not only those with the first pair's lines: where four or more
  // lines meet, (h, g) would otherwise repeat the zeros of (a, b).
  std::array<std::uint16_t, most> same_point{};
  auto mark_all = [&](const std::array<std::size_t, most>& through, std::size_t count) {
    for (std::size_t s = 0; s < count; ++s)
      for (std::size_t t = s + 1; t < count; ++t) {
        const std::size_t i = std::min(through[s], through[t]), j = std::max(through[s], through[t]);
        same_point[i] = static_cast<std::uint16_t>(same_point[i] | (1u << j));
      }
  };
  // Every vertex of the (line-free) intersection is the crossing of two
  // non-parallel boundary lines lying in every half-plane; conversely such a
  // crossing is a vertex.  A non-empty line-free convex set has a vertex.
  for (std::size_t ia = 0; ia < n; ++ia)
    for (std::size_t ib = ia + 1; ib < n; ++ib) {
      if (same_point[ia] & (1u << ib)) continue;
      const hp_line &a = lines[ia], &b = lines[ib];
      // Two non-edge lines cross at a vertex of `inner` or nowhere useful: a
      // point of the inner set on two of its non-parallel lines is its vertex.
      if (inner && a.kind != hp_line::edge && b.kind != hp_line::edge) continue;
      // An apex is the crossing of every two lines through it: judged once.
      const int apex = shared_apex(a, b);
      if (apex >= 0 && apex_state[static_cast<std::size_t>(apex)] != 0) continue;
      // Parallel and duplicate tests are about coincident structure, not the
      // kind: they are not recorded.
      const lines_orientation parallel{a, b};
      const int sw = (quick_ok ? pr.sign(parallel, cross(line_dir[ia], line_dir[ib])) : pr.sign(parallel)).value;
      if (sw == 0) continue;
      vertex c{a, b, apex, {0, 0}};
      const int sign_w = c.apex >= 0 ? 1 : sw;
      // The sides of c against the other half-planes.  point_of(ff, c), with
      // the lines' data at hand.
      homogeneous_point<filtered> fp;
      if (quick_ok && c.apex >= 0) {
        fp = {ff.apex[c.apex].x, ff.apex[c.apex].y, filtered{1, 1, 0}};
      } else if (quick_ok) {
        fp = crossing(ff.apex[a.apex], line_dir[ia], ff.apex[b.apex], line_dir[ib]);
      }
      point_cache c_cache;
      const vertex_point cp{&c, &c_cache};
      bool feasible = true;
      std::array<std::size_t, most> through{ia, ib};  // the lines found through c
      std::size_t n_through = 2;
      for (std::size_t ih = 0; ih < n && feasible; ++ih) {
        const hp_line& h = lines[ih];
        if (ih == ia || ih == ib || (c.apex >= 0 && passes_through(h, c.apex))) continue;  // on its line
        const int side = tie(against(ih, cp, fp));
        if (side == 0) through[n_through++] = ih;  // h through c too
        feasible = sign_w * side >= 0;
      }
      if (n_through > 2) mark_all(through, n_through);
      if (apex >= 0) apex_state[static_cast<std::size_t>(apex)] = feasible ? 1 : -1;
      if (!feasible) continue;
      bool seen = false;
      for (std::size_t vi = 0; vi < out.vertices.size() && !seen; ++vi) {
        if (c.apex >= 0 && out.vertices[vi].apex == c.apex) {
          seen = true;
          break;
        }
        // Distinct when the filter proves either coordinate difference
        // non-zero; else the same when both are exactly zero.
        using differ = points_differ<vertex_point>;
        const std::array<filtered, 2> quick = {differ::eval(false, fp, kept_points[vi]),
                                               differ::eval(true, fp, kept_points[vi])};
        if (quick_ok && (filtered_sign(quick[0]).is_certain_nonzero() || filtered_sign(quick[1]).is_certain_nonzero()))
          continue;
        auto same = [&](bool y) {
          const vertex_point kp{&out.vertices[vi], &kept[vi]};
          const differ pred{y, &cp, &kp};
          return (quick_ok ? pr.sign(pred, quick[y]) : pr.sign(pred)).value == 0;
        };
        seen = same(false) && same(true);
      }
      if (!seen) {
        pr.signs().ensure_upward();
        c.approx = approximate(pr, c, cp.of(pr.interval_frame()));
        out.vertices.push_back(c);
        kept_points.push_back(fp);
        kept.push_back(std::move(c_cache));
      }
    }
  if (out.vertices.empty()) {
    out.tie = tie.level();
    return out;
  }

  // Recession cone: the sector directions lying in all three direction cones.
  int recession_dim = 0;
  std::optional<std::pair<int, side>> ray;  // (contact, side) of one recession direction
  if (may_be_unbounded) {
    std::vector<std::pair<int, side>> members;
    for (int i = 0; i < 3; ++i)
      for (const side sd : {minus, plus}) {
        bool in_all = true;
        for (int k = 0; k < 3 && in_all; ++k) {
          if (k == i) continue;  // d_i+- bounds its own closed cone
          in_all = tie(pr.sign(rays_orientation{k, minus, i, sd})) >= 0 && tie(pr.sign(rays_orientation{i, sd, k, plus})) >= 0;
        }
        if (in_all) members.push_back({i, sd});
      }
    if (!members.empty()) {
      recession_dim = 1;
      ray = members.front();
      std::array<double, 2> sum = {0, 0};
      for (const auto& m : members) {
        // The first member against itself is identically parallel: not a
        // sign to ask (its exact zero would read as a tie of the polygon).
        if (m != *ray && tie(pr.sign(rays_orientation{ray->first, ray->second, m.first, m.second})) != 0)
          recession_dim = 2;
        // Each member's direction, approximated from the interval frame and
        // made unit (contacts' directions have scales of their own): their
        // sum is inside the cone they span.
        const vec2<interval>& d = pr.interval_frame().dir[m.first][m.second];
        const double x = midpoint(d.x), y = midpoint(d.y), l = std::hypot(x, y);
        if (l > 0 && std::isfinite(l)) sum = {sum[0] + x / l, sum[1] + y / l};
      }
      out.recession = sum;
    }
  }

  // Affine dimension of the vertices.
  const vertex& v0 = out.vertices[0];
  int affine_dim = out.vertices.size() > 1 ? 1 : 0;
  if (out.vertices.size() > 2) {
    const vertex& v1 = out.vertices[1];
    for (std::size_t t = 2; t < out.vertices.size() && affine_dim < 2; ++t)
      if (tie(pr.sign(vertices_orientation{&v0, &v1, &out.vertices[t]})) != 0) affine_dim = 2;
  }

  out.bounded = recession_dim == 0;
  if (recession_dim == 2 || affine_dim == 2) {
    out.kind = polygon_kind::polygon;
  } else if (recession_dim == 0) {
    out.kind = affine_dim == 0 ? polygon_kind::point : polygon_kind::segment;
  } else if (affine_dim == 0) {
    out.kind = polygon_kind::segment;  // a ray
  } else {
    // Collinear vertices plus a ray: a ray iff the ray runs along their line.
    const int s = tie(pr.sign(vertices_line_against_ray{&v0, &out.vertices[1], ray->first, ray->second}));
    out.kind = s == 0 ? polygon_kind::segment : polygon_kind::polygon;
  }
  out.tie = tie.level();
  return out;
}

}  // namespace concur::detail
