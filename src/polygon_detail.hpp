#pragma once
// The fast exact layer's half-plane intersection, and the CGAL construction
// behind a small interface (src/polygon_cgal.cpp is the one translation unit
// that includes CGAL's Boolean set operations).

#include <array>
#include <optional>
#include <vector>

#include "concur/criterion.hpp"
#include "concur/polygon.hpp"
#include "exact/prepared.hpp"

namespace concur::detail {

/// A boundary line of a closed half-plane {x : cross(dir, x - r_apex) >= 0}.
struct hp_line {
  enum kind_t { sector_minus, sector_plus, edge } kind;  ///< dir = d_apex-, -d_apex+, r_{apex+1} - r_apex
  int apex;
};

template <class F>
[[gnu::always_inline]] inline vec2<F> direction(const frame<F>& f, const hp_line& l) {
  switch (l.kind) {
    case hp_line::sector_minus: return f.dir[l.apex][minus];
    case hp_line::sector_plus: return -f.dir[l.apex][plus];
    case hp_line::edge: break;
  }
  return f.apex[(l.apex + 1) % 3] - f.apex[l.apex];
}

/// Does the line pass through apex p?
inline bool passes_through(const hp_line& l, int p) {
  return l.apex == p || (l.kind == hp_line::edge && (l.apex + 1) % 3 == p);
}

/// The apex two lines share, or -1.  Two distinct lines through one apex
/// cross exactly there, which is known without arithmetic.
inline int shared_apex(const hp_line& a, const hp_line& b) {
  for (int p = 0; p < 3; ++p)
    if (passes_through(a, p) && passes_through(b, p)) return p;
  return -1;
}

/// A vertex of a half-plane intersection: the crossing of two boundary lines.
struct vertex {
  hp_line a, b;
  int apex = -1;                 ///< the apex it is, when the lines share one
  std::array<double, 2> approx;  ///< coordinates in the interval frame's scale, approximate
};

/// A point in homogeneous form: P / W.
template <class F>
struct homogeneous_point {
  F x, y, w;
};

/// The crossing of the lines r_a + t d_a and r_b + s d_b: P / W with
/// W = cross(d_a, d_b), P = W r_a + cross(r_b - r_a, d_b) d_a.
template <class F>
homogeneous_point<F> crossing(const vec2<F>& ra, const vec2<F>& da, const vec2<F>& rb, const vec2<F>& db) {
  const F w = cross(da, db);
  const F n = cross(rb - ra, db);
  return {w * ra.x + n * da.x, w * ra.y + n * da.y, w};
}

template <class F>
homogeneous_point<F> point_of(const frame<F>& f, const vertex& v) {
  if (v.apex >= 0) {
    const F& x = f.apex[v.apex].x;
    return {x, f.apex[v.apex].y, one_like(x)};
  }
  return crossing(f.apex[v.a.apex], direction(f, v.a), f.apex[v.b.apex], direction(f, v.b));
}

/// W cross(d_h, P / W - r_h) for a vertex at P / W (point_of): the side of
/// half-plane h the vertex is on, times the sign of its W.
template <class F>
F side(const frame<F>& f, const homogeneous_point<F>& p, const hp_line& h) {
  const vec2<F> dh = direction(f, h);
  const vec2<F>& r = f.apex[h.apex];
  return dh.x * (p.y - p.w * r.y) - dh.y * (p.x - p.w * r.x);
}

/// Approximate coordinates of a vertex, in the interval frame's scale (the
/// exact frame's times 2^-apex_exponent); nearly parallel lines are evaluated
/// from the exact construction in high precision.
std::array<double, 2> approximate(const prepared& pr, const vertex& v);
/// As above, from v's interval point (point_of on the interval frame).
std::array<double, 2> approximate(const prepared& pr, const vertex& v, const homogeneous_point<interval>& p);

/// The exact result of intersecting closed half-planes.
struct region {
  polygon_kind kind = polygon_kind::empty;
  bool bounded = true;
  std::vector<vertex> vertices;  ///< distinct vertices (unordered)
};

/// Intersects the closed half-planes of `lines`; `recession` lists the
/// candidate recession directions (sector boundary directions) or is empty
/// for a set known to be bounded.  Requires all sectors to exist.
/// `inner`, when given, is the intersection of the non-edge lines' half-planes
/// (T when intersecting with the triangle): its vertices are tested against
/// the edges only and crossings of two non-edge lines are not enumerated again.
region intersect(const prepared& pr, const std::vector<hp_line>& lines, bool may_be_unbounded,
                 const region* inner = nullptr);

/// The half-planes of T, and of T ∩ triangle.
const std::vector<hp_line>& sector_lines();
const std::vector<hp_line>& sector_and_edge_lines();

/// 2D geometry from CGAL Boolean intersection (sqrt kernel), in the interval
/// frame's scaling (the exact frame's apexes times 2^-apex_exponent).
struct cgal_region {
  bool nonempty = false;
  std::vector<std::array<double, 2>> vertices;  ///< CCW, approximate; clipping vertices included
};

/// T (and T ∩ triangle when `with_triangle`) by Boolean intersection of the
/// sectors clipped to triangles (r_i, r_i + lambda_i d_i-, r_i + lambda_i d_i+),
/// lambda in the interval frame's units.
cgal_region cgal_intersection(const prepared& pr, const std::array<double, 3>& lambda, bool with_triangle);

/// Whether every number the CGAL cones are built from lies within 2^+-300,
/// and within 2^300 of each other (zeros aside), so that the lazy kernel's double approximations and their
/// products stay normal.  Beyond it (magnitudes ~1e-360 beside 1 in one
/// grasp) CGAL 5.5's sweep was seen to reach an unreachable branch
/// (fuzz_shapes, UBSan): the caller then takes the exact vertices.
bool cgal_frame_fits(const prepared& pr);

/// The criterion's per-permutation (inside, boundary, outside) counts
/// recomputed independently with CGAL rays and predicates (tests).
std::array<std::array<int, 3>, 3> cgal_criterion_counts(const prepared& pr);

polygon_analysis polygons_of(const prepared& pr, const criterion_result& crit, bool boolean_polygon = true);

}  // namespace concur::detail
