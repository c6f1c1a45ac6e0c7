#pragma once
/// @file halfplane.hpp
/// The geometry of the half-plane intersections behind both polygons: the
/// boundary lines (sector boundaries, triangle edges), their crossings as
/// homogeneous points, over any frame's number type.  The signs about them
/// are in predicates.hpp.

#include <array>

#include "exact/frame.hpp"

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
[[gnu::always_inline]] inline homogeneous_point<F> crossing(const vec2<F>& ra, const vec2<F>& da, const vec2<F>& rb,
                                                            const vec2<F>& db) {
  const F w = cross(da, db);
  const F n = cross(rb - ra, db);
  return {w * ra.x + n * da.x, w * ra.y + n * da.y, w};
}

template <class F>
[[gnu::always_inline]] inline homogeneous_point<F> point_of(const frame<F>& f, const vertex& v) {
  if (v.apex >= 0) {
    const F& x = f.apex[v.apex].x;
    return {x, f.apex[v.apex].y, one_like(x)};
  }
  return crossing(f.apex[v.a.apex], direction(f, v.a), f.apex[v.b.apex], direction(f, v.b));
}

}  // namespace concur::detail
