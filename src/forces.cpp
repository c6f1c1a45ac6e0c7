// Exact force closure of a three-finger grasp: the internal-force cone's
// extreme rays, a witness, and its lines of action (docs/forces.md).
#include "concur/forces.hpp"

#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "internal.hpp"

namespace concur {
namespace detail {
namespace {

struct ray_of_cone {
  int m, n, sign;  // sign * (g_m x g_n)
};

/// w = sum of the candidate extreme rays kept, over F.
template <class F>
row3<F> witness(const frame<F>& f, const std::vector<ray_of_cone>& kept) {
  const auto g = internal_force_rows(f);
  row3<F> w = {zero_like(g[0][0]), zero_like(g[0][0]), zero_like(g[0][0])};
  for (const ray_of_cone& r : kept) {
    const row3<F> c = cross3(g[r.m], g[r.n]);
    for (int t = 0; t < 3; ++t) w[t] = r.sign > 0 ? w[t] + c[t] : w[t] - c[t];
  }
  return w;
}

struct make_rows {
  template <class F>
  six_rows<F> operator()(const frame<F>& f) const {
    return internal_force_rows(f);
  }
};
struct make_witness {
  const std::vector<ray_of_cone>* kept;
  template <class F>
  row3<F> operator()(const frame<F>& f) const {
    return witness(f, *kept);
  }
};
using rows_cache = frame_cache<six_rows, make_rows>;
using witness_cache = frame_cache<row3, make_witness>;

}  // namespace

force_closure_result force_closure_of(const prepared& pr, bool* cone_is_zero) {
  force_closure_result out;
  if (cone_is_zero) *cone_is_zero = false;
  if (!pr.all_sectors_exist()) return out;
  // The closed cone {a : G a >= 0} is pointed (G has rank 3: G a = 0 forces
  // every f_i onto two independent directions, so f = 0 and a = 0), so every
  // extreme ray is +-(g_m x g_n) for two rows.  The open cone {G a > 0} is
  // non-empty iff the sum of all admissible such candidates satisfies it.
  // The rows once in the filter, and per pair its cross product: the quick
  // value of row_against_ray.
  std::optional<sign_oracle::upward_scope> upward;  // the decision's signs; ended before the approximations
  upward.emplace(pr.signs());
  const bool filter = pr.filter_ok();
  const frame<filtered>& ff = pr.filter_frame();
  const six_rows<filtered> gr = filter ? internal_force_rows(ff) : six_rows<filtered>{};
  rows_cache rows{make_rows{}};
  std::vector<ray_of_cone> kept;
  kept.reserve(15);
  tie_record candidates;
  for (int m = 0; m < 6; ++m)
    for (int n = m + 1; n < 6; ++n) {
      const row3<filtered> c = filter ? cross3(gr[m], gr[n]) : row3<filtered>{};
      bool nonneg = true, nonpos = true, nonzero = false;
      for (int p = 0; p < 6 && (nonneg || nonpos); ++p) {
        if (p == m || p == n) continue;
        using pred = row_against_ray<rows_cache>;
        const int s = candidates(pr.sign(pred{p, m, n, &rows}, pred::eval(gr[p], c)));
        nonneg = nonneg && s >= 0;
        nonpos = nonpos && s <= 0;
        nonzero = nonzero || s != 0;
      }
      if (!nonzero) continue;  // g_m || g_n (the candidate is 0) or a degenerate pair
      if (nonneg) kept.push_back({m, n, +1});
      else if (nonpos) kept.push_back({m, n, -1});
    }
  if (kept.empty()) {
    if (cone_is_zero) *cone_is_zero = true;
    out.decision_tie = candidates.level();
    return out;
  }
  // Decisive: the six signs of G w (w certifies feasibility when all are
  // positive, and a non-positive one shows infeasibility).
  tie_record decisive;
  const row3<filtered> w_f = filter ? witness(ff, kept) : row3<filtered>{};
  witness_cache wc{make_witness{&kept}};
  for (int p = 0; p < 6; ++p) {
    const int s = decisive(pr.sign(row_against_witness<rows_cache, witness_cache>{p, &rows, &wc}, dot3(gr[p], w_f)));
    if (s <= 0) {
      out.decision_tie = decisive.level();
      return out;
    }
  }
  out.force_closure = true;
  out.decision_tie = decisive.level();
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
  for (int i = 0; i < 3; ++i) r[i] = pr.approx_position(i);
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
  const vec2<filtered> f1_f = internal_force(ff, w_f, 0), f2_f = internal_force(ff, w_f, 1);
  const filtered den_f = cross(f1_f, f2_f);
  const int den = pr.sign(witness_lines_orientation<witness_cache>{&wc}, den_f).value;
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
      using pred = meeting_point_against_edge<witness_cache>;
      const filtered quick = pred::eval(den_f, nn_f, ff.apex[(i + 1) % 3] - ff.apex[i], ff.apex[0] - ff.apex[i], f1_f);
      const int s = pr.sign(pred{i, &wc}, quick).value;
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

force_closure_result decide_force_closure(const grasp& g) { return detail::force_closure_of(detail::prepared(g)); }

}  // namespace concur
