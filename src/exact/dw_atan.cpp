// The arctangent in degrees of a double-word ball (dw_atan.hpp).
#include "exact/dw_atan.hpp"

#include <mpfr.h>

#include <array>
#include <cmath>

namespace concur::detail {
namespace {

/// A ball for the MPFR number v (256 bits) that is within 2^-250 of a real
/// relatively: hi = RN(v), lo = RN(v - hi) (v - hi exact at 256 bits), so
/// |v - hi - lo| <= 2^-53 |lo| <= 2^-106 |hi|; radius 2^-104 |hi| covers both.
dw_ball ball_of(const mpfr_t v) {
  mpfr_t rest;
  mpfr_init2(rest, 256);
  const double hi = mpfr_get_d(v, MPFR_RNDN);
  mpfr_sub_d(rest, v, hi, MPFR_RNDN);
  const double lo = mpfr_get_d(rest, MPFR_RNDN);
  mpfr_clear(rest);
  return {hi, lo, 0x1p-104 * std::fabs(hi)};
}

struct atan_constants {
  std::array<dw_ball, 65> table;  ///< atan(k / 64) 180 / pi
  dw_ball degrees;                ///< 180 / pi
  atan_constants() {
    // Each value a few correctly rounded MPFR operations at 256 bits: within
    // 2^-250 relatively.
    mpfr_t pi, x;
    mpfr_inits2(256, pi, x, (mpfr_ptr) nullptr);
    mpfr_const_pi(pi, MPFR_RNDN);
    mpfr_ui_div(x, 180, pi, MPFR_RNDN);
    degrees = ball_of(x);
    for (int k = 0; k <= 64; ++k) {
      mpfr_set_ui(x, static_cast<unsigned long>(k), MPFR_RNDN);
      mpfr_div_2ui(x, x, 6, MPFR_RNDN);  // k / 64, exact
      mpfr_atan(x, x, MPFR_RNDN);
      mpfr_mul_ui(x, x, 180, MPFR_RNDN);
      mpfr_div(x, x, pi, MPFR_RNDN);
      table[static_cast<std::size_t>(k)] = k == 0 ? dw_ball{} : ball_of(x);
    }
    mpfr_clears(pi, x, (mpfr_ptr) nullptr);
    // Their per-thread caches (pi, a pool of integers): the first use may be
    // in a thread that ends, which would leak them.
    mpfr_free_cache2(MPFR_FREE_LOCAL_CACHE);
  }
};
const atan_constants& constants() {
  static const atan_constants c;
  return c;
}

/// sqrt(y 2^f) for y in [1/2, 4) (a ball with a small radius) and |f| <= 1800:
/// sqrt(y 2^(f mod 2)) 2^((f - f mod 2) / 2), the scaling exact.
[[gnu::always_inline]] inline dw_ball sqrt_scaled(const dw_ball& y, long f) {
  const long odd = f & 1;
  return dw_times_power_of_two(sqrt(dw_times_power_of_two(y, odd)), (f - odd) / 2);
}

}  // namespace

CONCUR_DW_HOT dw_ball dw_atan_degrees(const dw_ball& t) {
  if (t.exact_zero()) return {};
  if (!t.finite() || !(std::fabs(t.hi) <= 1 + 0x1p-8) || !(t.r <= 0x1p-10)) return dw_unknown();
  const atan_constants& k = constants();
  // c = j / 64 nearest to t (j in 0..64); atan t = atan c + atan r, with
  // 1 + t c > 0 on the whole ball (t > -1/128 - 2^-10 when c > 0).
  const double j = std::fmin(64, std::fmax(0, std::nearbyint(64 * t.hi)));
  const double c = j / 64;
  const dw_ball r = j == 0 ? t : (t - dw_exact(c)) / (dw_exact(1) + t * dw_exact(c));
  // rho >= |r| for every real of r (rounded upwards by the factor), about
  // 1/128 when t's radius is small.
  const double rho = (std::fabs(r.hi) + std::fabs(r.lo) + r.r) * (1 + 0x1p-50);
  if (!(rho <= 1.0 / 64)) return dw_unknown();
  // atan r = r (1 - z Q(z)) + R, z = r^2, Q(z) = 1/3 - z/5 + z^2/7 - z^3/9,
  // |R| <= rho^11 / 11 (an alternating series whose terms decrease for
  // |r| < 1).  z <= 2^-12, so z Q needs only about 2^-50 absolutely: Q by
  // Horner in doubles at z's leading word, within 2^-50 of Q there (the
  // coefficients' roundings, 2^-55 each, and the steps', below 2^-53 (1/3 +
  // 1/5 + 1/7 + 2^-12)), plus |Q'| <= 1/4 times |z - hi_z| <= |lo_z| + r_z.
  const dw_ball z = r * r;
  const double zh = z.hi;
  const double q = 1.0 / 3 - zh * (1.0 / 5 - zh * (1.0 / 7 - zh * (1.0 / 9)));
  const dw_ball qb{q, 0, (0x1p-50 + 0.25 * (std::fabs(z.lo) + z.r)) * (1 + 0x1p-50)};
  dw_ball a = r * (dw_exact(1) - z * qb);
  const double rho2 = rho * rho, rho4 = rho2 * rho2, rho8 = rho4 * rho4;
  const double rest = rho8 * rho2 * rho / 11 * (1 + 0x1p-48);  // six roundings, each within 2^-53
  a.r = (a.r + rest) * (1 + 0x1p-50) + dw_ball_detail::underflow;
  return k.table[static_cast<std::size_t>(j)] + k.degrees * a;
}

CONCUR_DW_HOT dw_ball dw_atan_sqrt_degrees(const dw_ball& x, long e) {
  if (x.exact_zero()) return {};
  if (!x.finite() || !(x.hi >= 0x1p-1021) || !(x.r <= 0x1p-10 * x.hi)) return dw_unknown();
  // x = y 2^m with y in [1, 2): the scaling is exact for hi (a subnormal lo
  // errs by at most 2^-1075, within the added 2^-1060).
  const int m = std::ilogb(x.hi);
  const dw_ball y = dw_times_power_of_two(x, -m);
  const long f = e + m;  // x 2^e = y 2^f
  if (f < 0) {           // x 2^e < 1: t = sqrt(y 2^f) < 1
    if (f < -1800) return dw_unknown();
    return dw_atan_degrees(sqrt_scaled(y, f));
  }
  // x 2^e >= 1: atan t = 90 degrees - atan(1 / t), 1 / t^2 = (1 / y) 2^-f
  // <= 1 with 1 / y in (1/2, 1].
  if (f > 1800) return {90, 0, 0x1p-893};  // atan(1 / t) 180 / pi < 2^-900 180 / pi
  return dw_exact(90) - dw_atan_degrees(sqrt_scaled(dw_exact(1) / y, -f));
}

}  // namespace concur::detail
