// Both polygons of a prepared grasp: kinds and vertices exactly (halfplane.cpp),
// the concurrent boundary by CGAL (polygon_cgal.cpp), areas approximated.
#include "concur/polygon.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>

#include "area.hpp"
#include "cgal_core_report.hpp"
#include "exact/rounding.hpp"
#include "explain.hpp"
#include "halfplane.hpp"
#include "internal.hpp"
#include "judgment.hpp"
#include "polygon_cgal.hpp"

namespace concur {

const char* to_string(polygon_kind k) {
  switch (k) {
    case polygon_kind::empty: return "empty";
    case polygon_kind::point: return "point";
    case polygon_kind::segment: return "segment";
    case polygon_kind::polygon: return "polygon";
  }
  return "?";
}

namespace detail {
namespace {

/// Upper bound of alpha + beta for p - r_i = alpha d_i- + beta d_i+ over the vertices.
double reach(const prepared& pr, int i, const std::vector<vertex>& vs) {
  double ub = 0;
  for (const vertex& v : vs) {
    auto value = [&](const auto& f) {
      const auto p = point_of(f, v);
      const vec2<std::decay_t<decltype(p.w)>> rel{p.x - p.w * f.apex[i].x, p.y - p.w * f.apex[i].y};
      const auto num = cross(rel, f.dir[i][plus]) + cross(f.dir[i][minus], rel);
      return num / (p.w * cross(f.dir[i][minus], f.dir[i][plus]));
    };
    double hi;
    {
      CGAL::Protect_FPU_rounding<true> guard;
      hi = value(pr.interval_frame()).sup();
    }
    if (!std::isfinite(hi)) return HUGE_VAL;
    ub = std::max(ub, hi);
  }
  return ub;
}

double shoelace(const std::vector<std::array<double, 2>>& pts) {
  double twice = 0;
  for (std::size_t t = 0; t < pts.size(); ++t) {
    const auto& p = pts[t];
    const auto& q = pts[(t + 1) % pts.size()];
    twice += p[0] * q[1] - p[1] * q[0];
  }
  return std::abs(twice) / 2;
}

/// Keeps the CGAL vertices that are vertices of T, not of the clipping: a
/// vertex of T has alpha + beta <= reach_i < lambda_i / 2 for every sector,
/// a clipping vertex has alpha + beta = lambda_i for one; the gap is far
/// beyond the error of the double approximations.
std::vector<std::array<double, 2>> drop_clipping(const prepared& pr, const std::vector<std::array<double, 2>>& vs,
                                                 const std::array<double, 3>& lambda) {
  std::vector<std::array<double, 2>> out;
  const auto& f = pr.interval_frame();
  for (const auto& v : vs) {
    bool clipped = false;
    for (int i = 0; i < 3 && !clipped; ++i) {
      const double rx = v[0] - midpoint(f.apex[i].x), ry = v[1] - midpoint(f.apex[i].y);
      const double mx = midpoint(f.dir[i][minus].x), my = midpoint(f.dir[i][minus].y);
      const double px = midpoint(f.dir[i][plus].x), py = midpoint(f.dir[i][plus].y);
      const double reach = ((rx * py - ry * px) + (mx * ry - my * rx)) / (mx * py - my * px);
      clipped = reach > 0.75 * lambda[i];
    }
    if (!clipped) out.push_back(v);
  }
  return out;
}

/// The finite vertices of an unbounded region from the start of its boundary
/// chain (docs/cli.md): a polygon's, counter-clockwise, are rotated so that
/// the one pair of consecutive vertices not joined by an edge is (last,
/// first) -- the pair with the recession direction `d` on its right, which
/// every edge has on its left; a ray's are sorted along `d`.  An order only.
void start_of_chain(std::vector<std::array<double, 2>>& pts, const std::array<double, 2>& d, polygon_kind kind) {
  const std::size_t n = pts.size();
  if (kind != polygon_kind::polygon) {
    std::sort(pts.begin(), pts.end(), [&](const auto& p, const auto& q) {
      return p[0] * d[0] + p[1] * d[1] < q[0] * d[0] + q[1] * d[1];
    });
    return;
  }
  std::size_t gap = 0;
  double lowest = HUGE_VAL;
  for (std::size_t j = 0; j < n; ++j) {
    const auto& p = pts[j];
    const auto& q = pts[(j + 1) % n];
    const double ex = q[0] - p[0], ey = q[1] - p[1], l = std::hypot(ex, ey);
    const double side = l > 0 ? (ex * d[1] - ey * d[0]) / l : HUGE_VAL;  // cross(q - p, d), per unit edge
    if (side < lowest) {
      lowest = side;
      gap = j;
    }
  }
  std::rotate(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>((gap + 1) % n), pts.end());
}

/// r's vertex indices in angular order about their centroid from angle -pi
/// up (by a pseudo-angle in (-2, 2] that increases with the angle, computed
/// once each from the approximations).
std::vector<std::size_t> angular_order(const region& r) {
  double cx = 0, cy = 0;
  for (const vertex& v : r.vertices) {
    cx += v.approx[0] / static_cast<double>(r.vertices.size());
    cy += v.approx[1] / static_cast<double>(r.vertices.size());
  }
  std::vector<std::pair<double, std::size_t>> keyed;
  keyed.reserve(r.vertices.size());
  for (std::size_t k = 0; k < r.vertices.size(); ++k) {
    const auto& v = r.vertices[k].approx;
    const double dx = v[0] - cx, dy = v[1] - cy, l1 = std::abs(dx) + std::abs(dy);
    const double t = l1 > 0 ? dy / l1 : 0;  // sin-like in [-1, 1]
    keyed.push_back({dx >= 0 ? t : (t >= 0 ? 2 - t : -2 - t), k});
  }
  std::sort(keyed.begin(), keyed.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  std::vector<std::size_t> out;
  out.reserve(keyed.size());
  for (const auto& k : keyed) out.push_back(k.second);
  return out;
}

/// CGAL's counter-clockwise boundary as r's vertex indices (each point the
/// exact vertex nearest it), or nothing when they are not one per point.
std::optional<std::vector<std::size_t>> matched(const region& r, const std::vector<std::array<double, 2>>& pts) {
  if (pts.size() != r.vertices.size()) return std::nullopt;  // (polygons_of drops such a boundary already)
  std::vector<std::size_t> out;
  std::vector<bool> used(r.vertices.size(), false);
  for (const auto& p : pts) {
    std::size_t best = 0;
    double dist = HUGE_VAL;
    for (std::size_t k = 0; k < r.vertices.size(); ++k) {
      const double dx = r.vertices[k].approx[0] - p[0], dy = r.vertices[k].approx[1] - p[1];
      const double d2 = dx * dx + dy * dy;
      if (d2 < dist) {
        dist = d2;
        best = k;
      }
    }
    if (used[best]) return std::nullopt;
    used[best] = true;
    out.push_back(best);
  }
  return out;
}

/// sign(a.c - b.c) for vertices a, b and frame coordinate c (0: x, 1: y),
/// exactly: from the interval points when they are apart, else by the cascade.
int compare_coordinate(const prepared& pr, const region& r, const interval_points& at, std::size_t a, std::size_t b,
                       int c) {
  // The frame's x axis is the line C1C2 (apex 0 at the origin, apex 1 on the
  // axis): a vertex on it has height 0 exactly, known without arithmetic
  // (the equilibrium polygon's vertices on that edge, where the cascade would
  // have to prove a zero).
  auto on_axis = [&](const vertex& v) {
    auto is_edge = [](const hp_line& l) { return l.kind == hp_line::edge && l.apex == 0; };
    return v.apex == 0 || v.apex == 1 || is_edge(v.a) || is_edge(v.b);
  };
  if (c == 1 && on_axis(r.vertices[a]) && on_axis(r.vertices[b])) return 0;
  if (at[a] && at[b]) {
    const interval &x = c == 0 ? at[a]->x : at[a]->y, &y = c == 0 ? at[b]->x : at[b]->y;
    if (x.sup() < y.inf()) return -1;
    if (x.inf() > y.sup()) return 1;
  }
  const vertex &va = r.vertices[a], &vb = r.vertices[b];
  auto weight_sign = [&](const vertex& v) { return v.apex >= 0 ? 1 : pr.sign(lines_orientation{v.a, v.b}).value; };
  return pr.sign(vertex_coordinate_order{va, vb, c}).value * weight_sign(va) * weight_sign(vb);
}

/// A bounded polygon's vertices from its lowest (then leftmost) one in the
/// frame, by exact comparisons: the printed start does not depend on the
/// approximations (vertices on one height are common: the triangle's edge
/// C1C2 is the frame's x axis).
void from_lowest(const prepared& pr, const region& r, const interval_points& at, std::vector<std::size_t>& order) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < order.size(); ++k) {
    int s = compare_coordinate(pr, r, at, order[k], order[best], 1);
    if (s == 0) s = compare_coordinate(pr, r, at, order[k], order[best], 0);
    if (s < 0) best = k;
  }
  std::rotate(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(best), order.end());
}

/// Whether two regions have the same kind and the same exact vertices (each
/// the crossing of the same two lines, or the same apex).
bool same_region(const region& a, const region& b) {
  if (a.kind != b.kind || a.bounded != b.bounded || a.vertices.size() != b.vertices.size()) return false;
  auto same_line = [](const hp_line& x, const hp_line& y) { return x.kind == y.kind && x.apex == y.apex; };
  for (const vertex& v : a.vertices) {
    bool found = false;
    for (const vertex& w : b.vertices)
      if (v.apex >= 0 ? w.apex == v.apex
                      : w.apex < 0 && ((same_line(v.a, w.a) && same_line(v.b, w.b)) || (same_line(v.a, w.b) && same_line(v.b, w.a)))) {
        found = true;
        break;
      }
    if (!found) return false;
  }
  return true;
}

polygon_result to_result(const prepared& pr, const region& r, const std::vector<std::array<double, 2>>* ordered) {
  const int a = static_cast<int>(pr.apex_exponent());  // coordinates are in the interval frame's scale
  polygon_result out;
  out.kind = r.kind;
  out.bounded = r.bounded;
  // The exact vertices in CGAL's counter-clockwise boundary order (default
  // path) or in angular order (fast path): both paths then print the same
  // numbers, the exact vertices' approximations.  (When the nearest exact
  // vertices are not one per CGAL point, the angular order is taken, and
  // for a bounded polygon area_of checks it with exact signs.)
  std::optional<std::vector<std::size_t>> order = ordered ? matched(r, *ordered) : angular_order(r);
  if (!order) order = angular_order(r);  // CGAL's points closer than the approximations tell apart
  const bool polygon = r.kind == polygon_kind::polygon && r.bounded;
  const interval_points at = points_of(pr, r);
  if (polygon && order->size() >= 2) from_lowest(pr, r, at, *order);
  if (polygon) {
    // The area from the exact vertices (which may correct the order).
    std::vector<std::size_t> by_area = *order;
    const std::vector<std::size_t> before = by_area;
    const certified_area area = area_of(pr, r, by_area, at);
    if (area.certified) {
      out.area = area.value;
      out.area_decimal = area.decimal;
      if (by_area != before) {  // the exact signs put the vertices in another order
        from_lowest(pr, r, at, by_area);
        order = by_area;
      }
    }
  }
  std::vector<std::array<double, 2>> pts;
  pts.reserve(order->size());
  for (std::size_t k : *order) pts.push_back(r.vertices[k].approx);
  if (!r.bounded && r.recession && pts.size() >= 2) start_of_chain(pts, *r.recession, r.kind);
  // Each printed vertex from its exact value (pts hold copies of the vertices' approximations).
  std::vector<bool> taken(r.vertices.size(), false);
  std::vector<std::size_t> which;
  which.reserve(pts.size());
  for (const auto& p : pts) {
    std::size_t k = 0;
    while (k < r.vertices.size() && (taken[k] || r.vertices[k].approx != p)) ++k;
    assert(k < r.vertices.size());  // pts are copies of the approximations
    if (k == r.vertices.size()) k = 0;
    taken[k] = true;
    which.push_back(k);
  }
  const std::vector<certified_xyz> xyz = vertices_of(pr, r, which, at);
  out.vertices.reserve(xyz.size());
  bool beyond = false;
  for (const certified_xyz& p : xyz) {
    out.vertices.push_back(p.value);
    beyond = beyond || p.out_of_range();
  }
  if (beyond)
    for (const certified_xyz& p : xyz) out.vertex_decimals.push_back(p.decimal);
  if (polygon && !out.area) out.area = pr.embedding().approx_area(shoelace(pts), 2 * a);  // never expected
  return out;
}

}  // namespace

exact_regions regions_of(const prepared& pr) {
  exact_regions out;
  if (!pr.all_sectors_exist()) return out;
  out.concurrent = intersect(pr, sector_lines(), true);
  if (out.concurrent.kind != polygon_kind::empty)
    out.equilibrium = intersect(pr, sector_and_edge_lines(), false, &out.concurrent);
  return out;
}

polygon_analysis polygons_of(const prepared& pr, const criterion_result& crit, const exact_regions& regions,
                             bool boolean_polygon) {
  polygon_analysis out;
  if (!pr.all_sectors_exist()) {
    out.cross_check = explain(crit, region{}, pr);
    return out;
  }
  const region& t = regions.concurrent;
  const region& e = regions.equilibrium;
  out.concurrent_tie = t.tie;
  std::optional<std::vector<std::array<double, 2>>> boundary;
  if (t.kind == polygon_kind::polygon && boolean_polygon) {
    // Clip each sector to the triangle (r_i, r_i + lambda d-, r_i + lambda d+),
    // lambda beyond every vertex of T (docs/polygon.md), and intersect them.
    std::array<double, 3> lambda;
    bool finite = true;
    for (int i = 0; i < 3; ++i) {
      lambda[i] = std::exp2(std::ceil(std::log2(2 * reach(pr, i, t.vertices) + 1)));
      // Beyond 2^200 (sectors of nearly 180 degrees) the lazy kernel's double
      // approximations would overflow in its predicates: use the exact
      // vertices instead (found by fuzzing).
      finite = finite && std::isfinite(lambda[i]) && lambda[i] <= 0x1p200;
    }
    if (finite && cgal_frame_fits(pr)) {
      try {
        const cgal_region g = cgal_intersection(pr, lambda, false);
        assert(g.nonempty);  // T is 2-dimensional: a regularised intersection keeps it
        boundary = drop_clipping(pr, g.vertices, lambda);
        assert(boundary->size() == t.vertices.size());
        if (boundary->size() != t.vertices.size()) boundary.reset();  // never expected: use the exact vertices
      } catch (const cgal_core_failure&) {
        boundary.reset();  // CORE could not go on (src/cgal_core_quiet.hpp): the exact vertices
      }
    }
  }
  out.concurrent = to_result(pr, t, boundary ? &*boundary : nullptr);
  // T inside the contact triangle: the equilibrium polygon is T itself (the
  // same exact vertices), and so is its certified output.
  if (same_region(t, e)) out.equilibrium = out.concurrent;
  else out.equilibrium = to_result(pr, e, nullptr);
  out.cross_check = explain(crit, t, pr);
  return out;
}

}  // namespace detail

polygon_analysis analyse_polygons(const grasp& g) {
  const detail::nearest_everywhere nearest;  // as judge(): the same doubles in every mode
  const detail::prepared p(g);
  return detail::polygons_of(p, detail::criterion_of(p), detail::regions_of(p), true);
}

}  // namespace concur
