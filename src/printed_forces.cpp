// The printed internal-force witness: its forces from its edge coefficients
// (the doubles nearest to the exact normalised forces, or the doubles' own
// arithmetic), and the exact check that each lies strictly inside its cone
// (docs/forces.md, docs/cli.md).
#include "printed_forces.hpp"

#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <optional>

#include "exact/pyramid.hpp"

namespace concur::detail {

namespace {

/// A filter input (exact/field.hpp) for x 2^-k, from x~, which is x exactly
/// or within 2^-52 |x~| of it, and 0 only when x is: the scaled x~ when it
/// is at least 2^-60 (normal, so the scaling was exact and the relative
/// error is kept: <= 2^-44 |y|), else 0 with the magnitude 2^-15 (the
/// rounding is monotone and 2^-60 a double, so |x 2^-k| <= 2^-60 (1 +
/// 2^-52) <= 2^-44 2^-15).
filtered filter_scaled(double x, int k) {
  if (x == 0) return {0, 0, 0};
  const double y = std::ldexp(x, -k);
  if (std::fabs(y) >= 0x1p-60) return {y, std::fabs(y), 64};
  return {0, 0x1p-15, 64};
}

/// The exponent that brings the largest |v_d| to [1/2, 1).
int scale_of(const std::array<double, 3>& v) {
  int e = 0;
  std::frexp(std::max({std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])}), &e);
  return e;
}

}  // namespace

int inside_circular_by_filter(const std::array<double, 3>& n, double mu, const std::array<double, 3>& f) {
  // Both tests are homogeneous in f and in n (degrees 1 and 2): each
  // vector is scaled by its own power of two to magnitudes below 1.
  const int kf = scale_of(f), kn = scale_of(n);
  std::array<filtered, 3> ff, nf;
  for (std::size_t d = 0; d < 3; ++d) {
    ff[d] = filter_scaled(f[d], kf);
    nf[d] = filter_scaled(n[d], kn);
  }
  const filtered m = filter_scaled(mu, 0);
  const filtered fn = ff[0] * nf[0] + ff[1] * nf[1] + ff[2] * nf[2];
  const uncertain_sign s_fn = filtered_sign(fn);
  if (!s_fn.is_certain()) return 0;
  if (s_fn.value() <= 0) return -1;
  // |f|^2 |n|^2 = (f.n)^2 + |f x n|^2: inside iff (1 + mu^2) (f.n)^2 > |f|^2 |n|^2.
  const filtered f2 = ff[0] * ff[0] + ff[1] * ff[1] + ff[2] * ff[2];
  const filtered n2 = nf[0] * nf[0] + nf[1] * nf[1] + nf[2] * nf[2];
  const filtered gap = (filtered{1, 1, 0} + m * m) * (fn * fn) - f2 * n2;
  const uncertain_sign s = filtered_sign(gap);
  if (!s.is_certain()) return 0;
  return s.value() > 0 ? 1 : -1;
}

std::array<mpz_class, 3> dyadic(const std::array<double, 3>& f, long& shift) {
  long lowest = 0;
  for (double x : f) {
    if (x == 0) continue;
    int e = 0;
    std::frexp(x, &e);
    lowest = std::min(lowest, static_cast<long>(e) - 53);
  }
  shift = -lowest;
  std::array<mpz_class, 3> out;
  for (int d = 0; d < 3; ++d) {
    mpq_class q(f[static_cast<std::size_t>(d)]);
    mpz_mul_2exp(q.get_num_mpz_t(), q.get_num_mpz_t(), static_cast<mp_bitcnt_t>(shift));
    q.canonicalize();
    out[static_cast<std::size_t>(d)] = q.get_num();  // exact: the denominator divides 2^shift
  }
  return out;
}

namespace {

mpq_class dot(const vector_3& a, const std::array<mpz_class, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// An interval enclosing the rational x (mpq_get_d truncates: x lies
/// between d and the next double away from zero), or nothing when x is
/// beyond the doubles' normal range.
std::optional<interval> enclosure(const mpq_class& x) {
  const double d = x.get_d();
  if (sgn(x) == 0) return interval(0);
  if (!std::isfinite(d) || std::fabs(d) < 0x1p-1000 || std::fabs(d) > 0x1p1000) return std::nullopt;
  return interval(std::nextafter(d, -HUGE_VAL), std::nextafter(d, HUGE_VAL));
}

/// Contact i's inward normal and coefficient as doubles for
/// inside_circular_by_filter: the exact double inputs when the grasp has
/// them, else each rational rounded toward zero (mpq_get_d), or nothing
/// when a non-zero one lies beyond 2^+-1000.
bool filter_cone_inputs(const prepared& pr, int i, std::array<double, 3>& n, double& mu) {
  if (pr.data().from_doubles()) {
    const planar_data::double_inputs& in = pr.data().doubles();
    n = in.normal[static_cast<std::size_t>(i)];
    mu = in.mu[static_cast<std::size_t>(i)];
    return true;
  }
  auto in_range = [](const rational& x, double& d) {
    d = sgn(x) == 0 ? 0.0 : x.get_d();
    return d == 0 ? sgn(x) == 0 : std::fabs(d) >= 0x1p-1000 && std::fabs(d) <= 0x1p1000;
  };
  const contact& c = pr.source()[i];
  for (int d = 0; d < 3; ++d)
    if (!in_range(c.inward_normal[static_cast<std::size_t>(d)], n[static_cast<std::size_t>(d)])) return false;
  return in_range(pr.source().friction_coefficient(i), mu);
}

/// The circular cone's test in interval arithmetic: +1 or -1 when the
/// intervals decide it, 0 when the exact test must.
int inside_by_intervals(const contact& c, const rational& mu, const std::array<double, 3>& f) {
  std::array<interval, 3> n;
  for (int d = 0; d < 3; ++d) {
    const auto e = enclosure(c.inward_normal[static_cast<std::size_t>(d)]);
    if (!e) return 0;
    n[static_cast<std::size_t>(d)] = *e;
  }
  const auto m = enclosure(mu);
  if (!m) return 0;
  CGAL::Protect_FPU_rounding<true> guard;
  const interval f0(f[0]), f1(f[1]), f2(f[2]);
  const interval fn = f0 * n[0] + f1 * n[1] + f2 * n[2];
  const interval lhs = (f0 * f0 + f1 * f1 + f2 * f2) * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  const interval rhs = (interval(1) + *m * *m) * (fn * fn);
  if (fn.sup() <= 0) return -1;
  if (fn.inf() > 0 && lhs.sup() < rhs.inf()) return 1;
  if (lhs.inf() >= rhs.sup()) return -1;
  return 0;
}

}  // namespace

bool strictly_inside(const prepared& pr, int i, const std::array<double, 3>& f,
                     std::optional<std::vector<std::array<mpz_class, 3>>>& facets) {
  const contact& c = pr.source()[i];
  const rational& mu = pr.source().friction_coefficient(i);
  for (double x : f)
    if (!std::isfinite(x)) return false;  // (GMP cannot take it, and it is no witness)
  if (c.edges.empty()) {
    std::array<double, 3> n_d;
    double mu_d = 0;
    if (filter_cone_inputs(pr, i, n_d, mu_d))
      if (const int s = inside_circular_by_filter(n_d, mu_d, f); s != 0) return s > 0;
    if (const int s = inside_by_intervals(c, mu, f); s != 0) return s > 0;
  }
  long shift = 0;
  const std::array<mpz_class, 3> z = dyadic(f, shift);  // f 2^shift, the same direction
  if (c.edges.empty()) {
    const mpq_class fn = dot(c.inward_normal, z);
    if (sgn(fn) <= 0) return false;
    const mpz_class ff = z[0] * z[0] + z[1] * z[1] + z[2] * z[2];
    const mpq_class nn = c.inward_normal[0] * c.inward_normal[0] + c.inward_normal[1] * c.inward_normal[1] +
                         c.inward_normal[2] * c.inward_normal[2];
    return mpq_class(ff * nn) < (1 + mu * mu) * fn * fn;
  }
  if (!facets) facets = pyramid_facets(c.edges, c.inward_normal);
  if (facets->empty()) return false;  // (never: concur::grasp admits solid pointed pyramids only)
  for (const std::array<mpz_class, 3>& h : *facets)
    if (sgn(dot3(h, z)) <= 0) return false;
  return true;
}

void unit_forces(const std::array<std::array<double, 3>, 3>& r, std::array<double, 3>& a,
                 std::array<std::array<double, 3>, 3>& f) {
  // A power-of-two prescale brings the coefficients to about 1 first (exact).
  double big_a = std::max({std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2])});
  if (big_a > 0 && std::isfinite(big_a)) {
    int e = 0;
    std::frexp(big_a, &e);
    for (double& x : a) x = std::ldexp(x, -e);
  }
  for (int d = 0; d < 3; ++d) {
    const double e12 = r[1][d] - r[0][d], e13 = r[2][d] - r[0][d], e23 = r[2][d] - r[1][d];
    f[0][d] = a[0] * e12 + a[1] * e13;
    f[1][d] = -a[0] * e12 + a[2] * e23;
    f[2][d] = -a[1] * e13 - a[2] * e23;
  }
  double largest = 0;
  for (const auto& v : f) largest = std::max(largest, std::hypot(v[0], v[1], v[2]));
  if (largest > 0 && std::isfinite(largest)) {
    for (auto& v : f)
      for (auto& x : v) x /= largest;
    for (auto& x : a) x /= largest;
  }
}

std::array<std::array<double, 3>, 3> positions_in_range(const prepared& pr, long& shift) {
  shift = 0;
  std::array<std::array<double, 3>, 3> r;
  bool fine = true;
  const grasp& g = pr.source();
  for (int i = 0; i < 3; ++i) {
    r[i] = pr.approx_position(i);
    for (int d = 0; d < 3; ++d) {
      const double x = r[i][d];
      fine = fine && (sgn(g[i].position[d]) == 0 || (std::fabs(x) > 0x1p-1000 && std::fabs(x) < 0x1p1000));
    }
  }
  if (fine) return r;
  long top = LONG_MIN;
  for (int i = 0; i < 3; ++i)
    for (const rational& x : g[i].position)
      if (sgn(x) != 0)
        top = std::max(top, static_cast<long>(mpz_sizeinbase(x.get_num_mpz_t(), 2)) -
                                static_cast<long>(mpz_sizeinbase(x.get_den_mpz_t(), 2)));
  shift = top;
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) {
      mpq_class y = g[i].position[d];
      if (shift > 0) mpq_div_2exp(y.get_mpq_t(), y.get_mpq_t(), static_cast<mp_bitcnt_t>(shift));
      else mpq_mul_2exp(y.get_mpq_t(), y.get_mpq_t(), static_cast<mp_bitcnt_t>(-shift));
      r[i][d] = y.get_d();
    }
  return r;
}

bool nearest_unit_forces(const prepared& pr, const std::array<double, 3>& a, std::array<std::array<double, 3>, 3>& f,
                         std::array<double, 3>& coefficients) {
  const dw_setup* s = pr.dw_frame();  // the frame and the map (not the area's scale: positions near 10^200)
  if (!s || !s->map_ok) return false;
  for (double x : a)
    if (!std::isfinite(x)) return false;
  const nearest_rounding nearest;  // the balls' algorithms need it
  const frame<dw_ball>& fr = s->f;
  // E_ij = R_j - R_i = dx u + dy v, (dx, dy) the frame points' difference
  // (the map R = origin + x u + y v, dw_frame.hpp), with u and v scaled by
  // 2^-t to magnitudes about 1 (exactly, but for a subnormal part, which
  // the balls' underflow term covers): so the squared lengths stay in range
  // at any input scale; F / L does not see the factor, a / L is scaled back.
  double big = 0;
  for (std::size_t d = 0; d < 3; ++d) big = std::max({big, std::fabs(s->u[d].hi), std::fabs(s->v[d].hi)});
  if (!(big > 0 && big < HUGE_VAL)) return false;
  int t = 0;
  std::frexp(big, &t);
  std::array<dw_ball, 3> u, v;
  for (std::size_t d = 0; d < 3; ++d) {
    u[d] = dw_times_power_of_two(s->u[d], -t);
    v[d] = dw_times_power_of_two(s->v[d], -t);
  }
  auto edge = [&](int i, int j) {
    const dw_ball dx = fr.apex[j].x - fr.apex[i].x, dy = fr.apex[j].y - fr.apex[i].y;
    std::array<dw_ball, 3> e;
    for (std::size_t d = 0; d < 3; ++d) e[d] = dx * u[d] + dy * v[d];
    return e;
  };
  const std::array<dw_ball, 3> e12 = edge(0, 1), e13 = edge(0, 2), e23 = edge(1, 2);
  const dw_ball a0 = dw_exact(a[0]), a1 = dw_exact(a[1]), a2 = dw_exact(a[2]);
  std::array<std::array<dw_ball, 3>, 3> force;
  std::array<dw_ball, 3> length2;
  for (std::size_t d = 0; d < 3; ++d) {
    force[0][d] = a0 * e12[d] + a1 * e13[d];
    force[1][d] = a2 * e23[d] - a0 * e12[d];
    force[2][d] = -(a1 * e13[d] + a2 * e23[d]);
  }
  // A coordinate the three positions share (a planar grasp's z) is exactly
  // 0 in every edge, so in every force: an exact zero, which the balls of
  // the map need not show.
  const grasp& g = pr.source();
  for (std::size_t d = 0; d < 3; ++d)
    if (g[0].position[d] == g[1].position[d] && g[1].position[d] == g[2].position[d])
      for (std::size_t i = 0; i < 3; ++i) force[i][d] = dw_ball{};
  for (std::size_t i = 0; i < 3; ++i)
    length2[i] = force[i][0] * force[i][0] + force[i][1] * force[i][1] + force[i][2] * force[i][2];
  // The largest squared length: the ball proved largest against the others
  // in turn, widened to cover each ball whose order against it the balls
  // leave open (then max_i |F_i|^2 lies in the result whichever real is the
  // largest: |x_j - c| <= |c_j - c| + r_j, and the difference's ball
  // encloses c_j - c).  A ball proved above the one kept (a chain of near
  // ties the single pass missed) gives up: the doubles' arithmetic.
  std::size_t top = 0;
  for (std::size_t j = 1; j < 3; ++j) {
    bool known = false;
    if (dw_sign(length2[j] - length2[top], known) > 0 && known) top = j;
  }
  dw_ball l2 = length2[top];
  if (!l2.finite() || !(l2.hi > 0) || !(l2.r <= 0x1p-10 * l2.hi)) return false;
  for (std::size_t j = 0; j < 3; ++j) {
    if (j == top) continue;
    const dw_ball gap = length2[j] - length2[top];
    bool known = false;
    const int order = dw_sign(gap, known);
    if (known && order <= 0) continue;  // below it, or equal
    if (known) return false;
    const double reach =
        (std::fabs(gap.hi) + std::fabs(gap.lo) + gap.r + length2[j].r) * (1 + 0x1p-50) + dw_ball_detail::underflow;
    l2.r = std::max(l2.r, reach);
  }
  const dw_ball length = sqrt(l2);
  std::array<std::array<double, 3>, 3> out;
  std::array<double, 3> coeff;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t d = 0; d < 3; ++d) {
      const std::optional<double> x = round_to_nearest(force[i][d] / length);
      if (!x) return false;
      out[i][d] = *x;
    }
  const std::array<dw_ball, 3> ab = {a0, a1, a2};
  for (std::size_t k = 0; k < 3; ++k) {
    const std::optional<double> x = round_to_nearest(ab[k] / length);
    if (!x) return false;
    // a / L = (a / L') 2^-t: exact, and still the nearest, in the normal range.
    const double c = std::ldexp(*x, -t);
    if (*x != 0 && !(std::fabs(c) >= DBL_MIN && std::fabs(c) <= DBL_MAX)) return false;
    coeff[k] = c;
  }
  f = out;
  coefficients = coeff;
  return true;
}

}  // namespace concur::detail
