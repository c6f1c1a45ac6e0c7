#pragma once
/// @file predicates.hpp
/// Every predicate concur decides, by name.  Each is a function object whose
/// operator() evaluates one polynomial on a frame of any number type (the
/// filter's, intervals, exact integers, Q(sqrt D1, sqrt D2, sqrt D3)); its
/// sign is taken by sign_oracle (oracle.hpp), the one cascade.
///
/// Where callers share subexpressions between predicates (a permutation's
/// crossings, the rows of the force matrix, a vertex's point), the predicate's
/// polynomial is written once, as a static eval() of those subexpressions:
/// operator() computes them from the frame and calls eval(), and a caller's
/// quick filter value is eval() of the same subexpressions cached in the
/// filter (sign_oracle::sign(pred, quick)).  So the quick form and the full
/// form are one expression by construction, evaluated in the same order.
///
/// Adding a predicate: a struct here with the indices it needs as members,
/// `template <class F> F operator()(const frame<F>&) const`, and an eval()
/// when callers cache its parts; then `pr.sign(pred)` (docs/architecture.md).
/// Exactness: the polynomials are exact; their signs are as exact as the
/// cascade (exact).

#include <array>

#include "exact/frame.hpp"
#include "exact/halfplane.hpp"

namespace concur::detail {

/// A per-frame cache with its maker: of(f) computes make(f) once per number
/// type (the exact stages of many predicates share it).  Not thread-safe.
template <template <class> class V, class Make>
class frame_cache {
 public:
  explicit frame_cache(Make make) : make_(std::move(make)) {}
  template <class F>
  const V<F>& of(const frame<F>& f) {
    return slots_.template get<F>([&] { return make_(f); });
  }

 private:
  Make make_;
  per_frame<V> slots_;
};

// ---------------------------------------------------------------------------
// Sectors, apexes and rays (the criterion, the recession cone)

/// v against boundary s of sector k's cone: cross(d_k-, v) for minus,
/// cross(v, d_k+) for plus.  Both are >= 0 iff v lies in the closed cone.
template <class F>
F against_boundary(const frame<F>& f, int k, side s, const vec2<F>& v) {
  return s == minus ? cross(f.dir[k][minus], v) : cross(v, f.dir[k][plus]);
}

/// Apex r_p against boundary s of the closed sector S_k (p != k).
struct apex_against_boundary {
  int p, k;
  side s;
  template <class F>
  F operator()(const frame<F>& f) const {
    return against_boundary(f, k, s, f.apex[p] - f.apex[k]);
  }
};

/// Orientation of the directions d_i(x) and d_j(y): cross(d_i(x), d_j(y)).
/// Zero iff the rays are parallel; with i = k it places d_j(y) against the
/// boundary of cone k (a direction in a cone).
struct rays_orientation {
  int i;
  side x;
  int j;
  side y;
  template <class F>
  F operator()(const frame<F>& f) const {
    return cross(f.dir[i][x], f.dir[j][y]);
  }
};

/// Apex r_p against the ray from r_q along d = d_q(s) (p != q), v = r_p - r_q:
/// `off_line` is cross(d, v), zero iff r_p lies on the ray's line; `along`
/// is dot(d, v), positive iff r_p lies ahead of r_q along it.
struct apex_and_ray {
  enum measure_t { off_line, along } measure;
  int p, q;
  side s;
  template <class F>
  F operator()(const frame<F>& f) const {
    const vec2<F>& d = f.dir[q][s];
    const vec2<F> v = f.apex[p] - f.apex[q];
    return measure == off_line ? cross(d, v) : dot(d, v);
  }
};

/// cross(r_j - r_i, d_c(s)): with c = j the sign of the parameter t of the
/// crossing of the rays r_i + t d_i(x) and r_j + u d_j(y) (times that of
/// their orientation), with c = i that of u.
struct apex_offset_against_ray {
  int i, j, c;
  side s;
  template <class F>
  F operator()(const frame<F>& f) const {
    return cross(f.apex[j] - f.apex[i], f.dir[c][s]);
  }
};

/// The crossing p of the rays r_i + t a and r_j + u b (a = d_i(x),
/// b = d_j(y)) against boundary s of sector k, times den = cross(a, b):
/// den (p - r_k) = den (r_i - r_k) + cross(r_j - r_i, b) a, so the value is
/// den * against(r_i - r_k) + cross(r_j - r_i, b) * against(a).
struct crossing_against_boundary {
  int i;
  side x;
  int j;
  side y;
  int k;
  side s;
  /// ab = cross(a, b), eb = cross(r_j - r_i, b), apex_side = against(r_i - r_k),
  /// dir_side = against(a).
  template <class F>
  static F eval(const F& ab, const F& eb, const F& apex_side, const F& dir_side) {
    return ab * apex_side + eb * dir_side;
  }
  template <class F>
  F operator()(const frame<F>& f) const {
    const vec2<F>& a = f.dir[i][x];
    const vec2<F>& b = f.dir[j][y];
    return eval(cross(a, b), cross(f.apex[j] - f.apex[i], b), against_boundary(f, k, s, f.apex[i] - f.apex[k]),
                against_boundary(f, k, s, a));
  }
};

// ---------------------------------------------------------------------------
// Internal forces (force closure)

template <class F>
using row3 = std::array<F, 3>;
template <class F>
using six_rows = std::array<row3<F>, 6>;

/// The six rows g of G: g . (a12, a13, a23) is cross(d_i-, f_i) or
/// cross(f_i, d_i+) for f_i written in the edge basis (2D frame).
template <class F>
six_rows<F> internal_force_rows(const frame<F>& f) {
  const vec2<F> e12 = f.apex[1] - f.apex[0], e13 = f.apex[2] - f.apex[0], e23 = f.apex[2] - f.apex[1];
  const F zero = zero_like(e12.x);
  const auto& d = f.dir;
  return {{
      {cross(d[0][minus], e12), cross(d[0][minus], e13), zero},  // f1 = a12 e12 + a13 e13
      {cross(e12, d[0][plus]), cross(e13, d[0][plus]), zero},
      {zero - cross(d[1][minus], e12), zero, cross(d[1][minus], e23)},  // f2 = -a12 e12 + a23 e23
      {zero - cross(e12, d[1][plus]), zero, cross(e23, d[1][plus])},
      {zero, zero - cross(d[2][minus], e13), zero - cross(d[2][minus], e23)},  // f3 = -a13 e13 - a23 e23
      {zero, zero - cross(e13, d[2][plus]), zero - cross(e23, d[2][plus])},
  }};
}

template <class F>
row3<F> cross3(const row3<F>& a, const row3<F>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

template <class F>
F dot3(const row3<F>& a, const row3<F>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// The contact plane's normal K = (r2 - r1) x (r3 - r2) of three points over
/// any number type (the filter, rationals): zero iff they are collinear or
/// coincident.
template <class F>
row3<F> contact_plane_normal(const std::array<row3<F>, 3>& r) {
  row3<F> a, b;
  for (int d = 0; d < 3; ++d) {
    a[d] = r[1][d] - r[0][d];
    b[d] = r[2][d] - r[1][d];
  }
  return cross3(a, b);
}

/// The internal force f_i (2D frame) of the coefficients a = (a12, a13, a23).
template <class F>
vec2<F> internal_force(const frame<F>& f, const row3<F>& a, int i) {
  const vec2<F> e12 = f.apex[1] - f.apex[0], e13 = f.apex[2] - f.apex[0], e23 = f.apex[2] - f.apex[1];
  auto mul = [](const F& s, const vec2<F>& v) { return vec2<F>{s * v.x, s * v.y}; };
  if (i == 0) return mul(a[0], e12) + mul(a[1], e13);
  if (i == 1) return mul(a[2], e23) - mul(a[0], e12);
  return -(mul(a[1], e13) + mul(a[2], e23));
}

/// Row p of G against the candidate extreme ray g_m x g_n of {a : G a >= 0}:
/// det(g_p, g_m, g_n) = g_p . (g_m x g_n).  `Rows` caches G per frame
/// (Rows::of(frame) -> six_rows).
template <class Rows>
struct row_against_ray {
  int p, m, n;
  Rows* rows;
  /// g_p and c = g_m x g_n.
  template <class F>
  static F eval(const row3<F>& gp, const row3<F>& c) {
    return dot3(gp, c);
  }
  template <class F>
  F operator()(const frame<F>& f) const {
    const auto& g = rows->of(f);
    return eval(g[p], cross3(g[m], g[n]));
  }
};

/// Row p of G applied to the witness w: (G w)_p, positive for every p iff w
/// certifies force closure.  `Witness` caches w per frame.
template <class Rows, class Witness>
struct row_against_witness {
  int p;
  Rows* rows;
  Witness* witness;
  template <class F>
  F operator()(const frame<F>& f) const {
    return dot3(rows->of(f)[p], witness->of(f));
  }
};

/// Orientation of the witness's forces f_1 and f_2: cross(f_1, f_2), zero
/// iff their lines of action are parallel.
template <class Witness>
struct witness_lines_orientation {
  Witness* witness;
  template <class F>
  F operator()(const frame<F>& f) const {
    const auto& w = witness->of(f);
    return cross(internal_force(f, w, 0), internal_force(f, w, 1));
  }
};

/// The meeting point p = r_1 + t f_1 of the witness's lines of action against
/// the triangle edge r_i r_{i+1}, times den = cross(f_1, f_2):
/// den cross(e, p - r_i) = den cross(e, r_1 - r_i) + N cross(e, f_1) with
/// N = cross(r_2 - r_1, f_2), e = r_{i+1} - r_i.
template <class Witness>
struct meeting_point_against_edge {
  int i;
  Witness* witness;
  /// den, N, e, base = r_1 - r_i, and f_1.
  template <class F>
  static F eval(const F& den, const F& n, const vec2<F>& e, const vec2<F>& base, const vec2<F>& f1) {
    return den * cross(e, base) + n * cross(e, f1);
  }
  template <class F>
  F operator()(const frame<F>& f) const {
    const auto& w = witness->of(f);
    const vec2<F> f1 = internal_force(f, w, 0), f2 = internal_force(f, w, 1);
    return eval(cross(f1, f2), cross(f.apex[1] - f.apex[0], f2), f.apex[(i + 1) % 3] - f.apex[i],
                f.apex[0] - f.apex[i], f1);
  }
};

// ---------------------------------------------------------------------------
// Half-plane intersections (both polygons)

/// Orientation of two boundary lines' directions: zero iff parallel.
struct lines_orientation {
  hp_line a, b;
  template <class F>
  F operator()(const frame<F>& f) const {
    return cross(direction(f, a), direction(f, b));
  }
};

/// Vertex a's frame coordinate c (0: x, 1: y) against vertex b's, in
/// homogeneous form: P_a.c W_b - P_b.c W_a = (a.c - b.c) W_a W_b (the
/// weights' signs are lines_orientation's, or +1 for an apex).
struct vertex_coordinate_order {
  vertex a, b;
  int c;
  template <class F>
  F operator()(const frame<F>& f) const {
    const homogeneous_point<F> p = point_of(f, a), q = point_of(f, b);
    return c == 0 ? p.x * q.w - q.x * p.w : p.y * q.w - q.y * p.w;
  }
};

/// The side of half-plane h a point P / W is on, times W:
/// W cross(d_h, P / W - r_h).  `Point` gives the point per frame
/// (Point::of(frame) -> homogeneous_point).
///
/// Two arrangements of the one polynomial, because their double stages
/// settle different signs: operator() is the factored form
/// d_h.x (P.y - W r.y) - d_h.y (P.x - W r.x), tight when the point is near
/// r_h; expanded() is cross(d_h, P) - W cross(d_h, r_h), whose line constant
/// and point a caller computes once for all lines and vertices.  They are
/// equal as polynomials (expand the products), and test_exact checks them
/// equal exactly on every line and vertex of a corpus; the cascade tries the
/// expanded one first (sign_oracle::sign with quick filter and interval).
template <class Point>
struct point_against_line {
  hp_line h;
  const Point* point;
  /// The line's direction d_h, its constant c = cross(d_h, r_h), the point.
  template <class F>
  static F expanded(const vec2<F>& dh, const F& c, const homogeneous_point<F>& p) {
    return dh.x * p.y - dh.y * p.x - p.w * c;
  }
  template <class F>
  static F factored(const vec2<F>& dh, const vec2<F>& r, const homogeneous_point<F>& p) {
    return dh.x * (p.y - p.w * r.y) - dh.y * (p.x - p.w * r.x);
  }
  template <class F>
  F operator()(const frame<F>& f) const {
    return factored(direction(f, h), f.apex[h.apex], point->of(f));
  }
};

/// One coordinate of two points P / W and Q / V compared: P_x V - Q_x W (or
/// y); both zero iff the points coincide.
template <class Point>
struct points_differ {
  bool y;
  const Point* p;
  const Point* q;
  template <class F>
  static F eval(bool y, const homogeneous_point<F>& a, const homogeneous_point<F>& b) {
    return y ? a.y * b.w - b.y * a.w : a.x * b.w - b.x * a.w;
  }
  template <class F>
  F operator()(const frame<F>& f) const {
    return eval(y, p->of(f), q->of(f));
  }
};

/// Orientation of three vertices (homogeneous determinant): zero iff they
/// are collinear.
struct vertices_orientation {
  const vertex *a, *b, *c;
  template <class F>
  F operator()(const frame<F>& f) const {
    const auto p = point_of(f, *a), q = point_of(f, *b), r = point_of(f, *c);
    return p.x * (q.y * r.w - q.w * r.y) - p.y * (q.x * r.w - q.w * r.x) + p.w * (q.x * r.y - q.y * r.x);
  }
};

/// The line through two vertices against the direction d_i(s): zero iff the
/// direction runs along the line.
struct vertices_line_against_ray {
  const vertex *a, *b;
  int i;
  side s;
  template <class F>
  F operator()(const frame<F>& f) const {
    const auto p = point_of(f, *a), q = point_of(f, *b);
    const vec2<F> along{q.x * p.w - p.x * q.w, q.y * p.w - p.y * q.w};
    return cross(along, f.dir[i][s]);
  }
};

}  // namespace concur::detail
