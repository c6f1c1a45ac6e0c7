#include "concur/forces.hpp"

#include <cmath>
#include <memory>
#include <optional>
#include <type_traits>
#include <vector>

#include "internal.hpp"

namespace concur {
namespace detail {
namespace {

template <class F>
using row = std::array<F, 3>;

/// The six rows g of G: g . (a12, a13, a23) is cross(d_i-, f_i) or
/// cross(f_i, d_i+) for f_i written in the edge basis (2D frame).
template <class F>
std::array<row<F>, 6> rows(const frame<F>& f) {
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
F det3(const row<F>& a, const row<F>& b, const row<F>& c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
}

template <class F>
row<F> cross3(const row<F>& a, const row<F>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

struct ray_of_cone {
  int m, n, sign;  // sign * (g_m x g_n)
};

/// w = sum of the candidate extreme rays kept, over F.
template <class F>
row<F> witness(const frame<F>& f, const std::vector<ray_of_cone>& kept) {
  const auto g = rows(f);
  row<F> w = {zero_like(g[0][0]), zero_like(g[0][0]), zero_like(g[0][0])};
  for (const ray_of_cone& r : kept) {
    const row<F> c = cross3(g[r.m], g[r.n]);
    for (int t = 0; t < 3; ++t) w[t] = r.sign > 0 ? w[t] + c[t] : w[t] - c[t];
  }
  return w;
}

template <class F>
vec2<F> force(const frame<F>& f, const row<F>& a, int i) {
  const vec2<F> e12 = f.apex[1] - f.apex[0], e13 = f.apex[2] - f.apex[0], e23 = f.apex[2] - f.apex[1];
  auto mul = [](const F& s, const vec2<F>& v) { return vec2<F>{s * v.x, s * v.y}; };
  if (i == 0) return mul(a[0], e12) + mul(a[1], e13);
  if (i == 1) return mul(a[2], e23) - mul(a[0], e12);
  return -(mul(a[1], e13) + mul(a[2], e23));
}


template <class F>
using six_rows = std::array<row<F>, 6>;

}  // namespace

force_closure_result force_closure_of(const prepared& pr, const grasp& g) {
  force_closure_result out;
  if (!pr.all_sectors_exist()) return out;
  // The closed cone {a : G a >= 0} is pointed (G has rank 3: G a = 0 forces
  // every f_i onto two independent directions, so f = 0 and a = 0), so every
  // extreme ray is +-(g_m x g_n) for two rows.  The open cone {G a > 0} is
  // non-empty iff the sum of all admissible such candidates satisfies it.
  // The rows once in the filter, and per pair its cross product: the quick
  // value of det3(g_p, g_m, g_n) = g_p . (g_m x g_n); prepared::sign takes
  // the full determinant only when that does not decide.
  std::optional<prepared::upward_scope> upward;  // the decision's signs; ended before the approximations
  upward.emplace(pr);
  const bool filter = pr.filter_ok();
  const frame<filtered>& ff = pr.filter_frame();
  const std::array<row<filtered>, 6> gr = filter ? rows(ff) : std::array<row<filtered>, 6>{};
  per_frame<six_rows> row_cache;
  auto rows_of = [&](const auto& f) -> const auto& {
    using F = std::decay_t<decltype(f.apex[0].x)>;
    return row_cache.get<F>([&] { return rows(f); });
  };
  std::vector<ray_of_cone> kept;
  kept.reserve(15);
  for (int m = 0; m < 6; ++m)
    for (int n = m + 1; n < 6; ++n) {
      const row<filtered> c = filter ? cross3(gr[m], gr[n]) : row<filtered>{};
      bool nonneg = true, nonpos = true, nonzero = false;
      for (int p = 0; p < 6 && (nonneg || nonpos); ++p) {
        if (p == m || p == n) continue;
        const int s = pr.sign(gr[p][0] * c[0] + gr[p][1] * c[1] + gr[p][2] * c[2], [&](const auto& f) {
          const auto& g = rows_of(f);
          return det3(g[p], g[m], g[n]);
        });
        nonneg = nonneg && s >= 0;
        nonpos = nonpos && s <= 0;
        nonzero = nonzero || s != 0;
      }
      if (!nonzero) continue;  // g_m || g_n (the candidate is 0) or a degenerate pair
      if (nonneg) kept.push_back({m, n, +1});
      else if (nonpos) kept.push_back({m, n, -1});
    }
  if (kept.empty()) {
    out.decision_tie = pr.take_tie();
    return out;
  }
  // Decisive: the six signs of G w (w certifies feasibility when all are
  // positive, and a non-positive one shows infeasibility).
  pr.take_tie();
  const row<filtered> w_f = filter ? witness(ff, kept) : row<filtered>{};
  per_frame<row> witness_cache;
  auto witness_of = [&](const auto& f) -> const auto& {
    using F = std::decay_t<decltype(f.apex[0].x)>;
    return witness_cache.get<F>([&] { return witness(f, kept); });
  };
  for (int p = 0; p < 6; ++p) {
    const int s = pr.sign(gr[p][0] * w_f[0] + gr[p][1] * w_f[1] + gr[p][2] * w_f[2], [&](const auto& f) {
      const auto& w = witness_of(f);
      const auto& gr = rows_of(f);
      return gr[p][0] * w[0] + gr[p][1] * w[1] + gr[p][2] * w[2];
    });
    if (s <= 0) {
      out.decision_tie = pr.take_tie();
      return out;
    }
  }
  out.force_closure = true;
  out.decision_tie = pr.take_tie();
  upward.reset();

  // The witness, approximated.
  internal_force_witness wit;
  std::array<double, 3> a;
  if (filter) {  // the filter's value of the same w (the interval frame's scale)
    for (int t = 0; t < 3; ++t) a[t] = w_f[t].v();
  } else {
    CGAL::Protect_FPU_rounding<true> guard;
    const auto w = witness(pr.interval_frame(), kept);
    for (int t = 0; t < 3; ++t) a[t] = midpoint(w[t]);
  }
  if (!(std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]))) {
    const auto w = witness(pr.exact_frame(), kept);
    for (int t = 0; t < 3; ++t) {
      const auto e = enclose(w[t]);
      a[t] = 0.5 * e.inf() + 0.5 * e.sup();
    }
  }
  std::array<std::array<double, 3>, 3> r;
  for (int i = 0; i < 3; ++i) r[i] = pr.approx_position(g, i);
  std::array<std::array<double, 3>, 3> f;
  double largest = 0;
  for (int d = 0; d < 3; ++d) {
    const double e12 = r[1][d] - r[0][d], e13 = r[2][d] - r[0][d], e23 = r[2][d] - r[1][d];
    f[0][d] = a[0] * e12 + a[1] * e13;
    f[1][d] = -a[0] * e12 + a[2] * e23;
    f[2][d] = -a[1] * e13 - a[2] * e23;
  }
  for (const auto& v : f) largest = std::max(largest, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
  if (largest > 0 && std::isfinite(largest)) {
    for (auto& v : f)
      for (auto& x : v) x /= largest;
    for (auto& x : a) x /= largest;
  }
  wit.forces = f;
  wit.coefficients = a;

  // Lines of action: r_i + t f_i.  Parallel iff cross(f_1, f_2) = 0.
  // The witness's forces in the filter, for the quick values of the signs below.
  const vec2<filtered> f1_f = force(ff, w_f, 0), f2_f = force(ff, w_f, 1);
  const filtered den_f = cross(f1_f, f2_f);
  const int den = pr.sign(den_f, [&](const auto& fr) {
    const auto& w = witness_of(fr);
    return cross(force(fr, w, 0), force(fr, w, 1));
  });
  if (den == 0) {
    wit.meet = lines_meet::parallel;
  } else {
    wit.meet = lines_meet::point;
    // p = r1 + t f1 with t = cross(r2 - r1, f2) / cross(f1, f2).  p lies in the
    // closed triangle iff den * cross(r_{i+1} - r_i, p - r_i) has sign(den) or is 0
    // for all i, where den (p - r_i) = den (r1 - r_i) + N f1.
    bool inside = true;
    const filtered nn_f = cross(ff.apex[1] - ff.apex[0], f2_f);
    for (int i = 0; i < 3 && inside; ++i) {
      const vec2<filtered> edge_f = ff.apex[(i + 1) % 3] - ff.apex[i];
      const filtered quick_in = den_f * cross(edge_f, ff.apex[0] - ff.apex[i]) + nn_f * cross(edge_f, f1_f);
      const int s = pr.sign(quick_in, [&](const auto& fr) {
        const auto& w = witness_of(fr);
        const auto f1 = force(fr, w, 0), f2 = force(fr, w, 1);
        const auto dn = cross(f1, f2), nn = cross(fr.apex[1] - fr.apex[0], f2);
        const auto edge = fr.apex[(i + 1) % 3] - fr.apex[i];
        return dn * cross(edge, fr.apex[0] - fr.apex[i]) + nn * cross(edge, f1);
      });
      inside = s == 0 || s == den;
    }
    wit.point_in_triangle = inside;
    // Approximate point, in 3D: p = r1 + t f1 with the double forces.
    const double d12[3] = {r[1][0] - r[0][0], r[1][1] - r[0][1], r[1][2] - r[0][2]};
    // Solve r1 + t f1 = r2 + s f2 in the least-squares sense (they meet exactly).
    const auto& f1 = f[0];
    const auto& f2 = f[1];
    const double a11 = f1[0] * f1[0] + f1[1] * f1[1] + f1[2] * f1[2];
    const double a12 = -(f1[0] * f2[0] + f1[1] * f2[1] + f1[2] * f2[2]);
    const double a22 = f2[0] * f2[0] + f2[1] * f2[1] + f2[2] * f2[2];
    const double b1 = d12[0] * f1[0] + d12[1] * f1[1] + d12[2] * f1[2];
    const double b2 = -(d12[0] * f2[0] + d12[1] * f2[1] + d12[2] * f2[2]);
    const double det = a11 * a22 - a12 * a12;
    const double t = (b1 * a22 - a12 * b2) / det;
    wit.point = std::array<double, 3>{r[0][0] + t * f1[0], r[0][1] + t * f1[1], r[0][2] + t * f1[2]};
  }
  out.witness = wit;
  return out;
}

}  // namespace detail

force_closure_result decide_force_closure(const grasp& g) {
  return detail::force_closure_of(detail::prepared(g), g);
}

}  // namespace concur
