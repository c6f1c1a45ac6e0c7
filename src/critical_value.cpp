// A critical value's description and arithmetic: the isolated root of an
// event polynomial turned into the public critical_value (rational or not,
// its double), its bounds and decimals, the margin and the probabilities
// computed from it (docs/critical-friction.md).  The search for the value is
// critical_friction.cpp.
#include "critical_value.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <mpfr.h>

#include "exact/polynomial.hpp"
#include "internal.hpp"

namespace concur {

const char* to_string(friction_event e) {
  switch (e) {
    case friction_event::sector_appears: return "sector_appears";
    case friction_event::pinch: return "pinch";
    case friction_event::concurrent: return "concurrent";
    case friction_event::parallel: return "parallel";
  }
  return "?";
}

namespace detail {
using namespace poly;

double nearest_or_inf(const mpq_class& x) {
  try {
    return nearest_double(x, "critical value");
  } catch (const std::invalid_argument&) {
    return HUGE_VAL;  // beyond binary64
  }
}

namespace {

/// Whether the isolated root is rational, and then which: Newton's method in
/// MPFR at doubling precisions proposes the simplest rational near the root,
/// and the exact sign of p there decides.  A rational root n/d of the
/// primitive p has d | lead(p) and n | p(0), so at a precision beyond four
/// times their bits the proposal is the root whenever it is rational.
std::optional<mpq_class> rational_root(const real_root& root) {
  const int_polynomial& p = root.polynomial;
  const long height = static_cast<long>(
      std::max(mpz_sizeinbase(p.back().get_mpz_t(), 2), mpz_sizeinbase(p.front().get_mpz_t(), 2)));
  const long enough = 4 * height + 64;
  mpfr_t x, v, d, t;
  mpfr_inits2(128, x, v, d, t, static_cast<mpfr_ptr>(nullptr));
  mpq_class mid = (root.lower + root.upper) / 2;
  mpfr_set_q(x, mid.get_mpq_t(), MPFR_RNDN);
  std::optional<mpq_class> found, previous;
  for (long prec = 128; !found; prec *= 2) {
    mpfr_prec_round(x, prec, MPFR_RNDN);
    mpfr_set_prec(v, prec);
    mpfr_set_prec(d, prec);
    mpfr_set_prec(t, prec);
    const int steps = prec == 128 ? 8 : 2;  // quadratic: twice the digits a step, once converged
    for (int step = 0; step < steps; ++step) {
      evaluate(p, x, v, d);
      if (mpfr_zero_p(d) || !mpfr_number_p(v)) break;
      mpfr_div(t, v, d, MPFR_RNDN);
      mpfr_sub(x, x, t, MPFR_RNDN);
    }
    mpq_class near;
    mpfr_get_q(near.get_mpq_t(), x);
    if (near >= root.lower && near <= root.upper) {
      // The simplest rational within a relative 2^-(prec/2) of x.
      mpq_class radius = abs(near) / mpq_class(mpz_class(1) << static_cast<mp_bitcnt_t>(prec / 2));
      const mpq_class candidate = near <= 0 ? mpq_class(0) : simplest_between(near - radius, near + radius);
      // Tested exactly once the proposal is stable (the same at two precisions).
      if (previous && *previous == candidate && candidate >= root.lower && candidate <= root.upper &&
          sign_at(p, candidate) == 0)
        found = candidate;
      previous = candidate;
    } else {
      mpfr_set_q(x, mid.get_mpq_t(), MPFR_RNDN);  // Newton left the interval: start again from its middle
    }
    if ((prec > enough && prec >= 256) || prec >= 4096) break;  // two precisions at least: the proposal must be stable
  }
  mpfr_clears(x, v, d, t, static_cast<mpfr_ptr>(nullptr));
  return found;
}

}  // namespace

/// Turns an isolated root into the public description (events added by the caller).
critical_value describe(real_root root) {
  // A useful interval: relatively 2^-64 narrow (still isolating); it also
  // starts the rational test's Newton iteration next to the root.
  for (int step = 0; !root.rational && step < 20000; ++step) {
    if (root.lower > 0 && log2_estimate(mpq_class((root.upper - root.lower) / root.lower)) < -64) break;
    bisect(root);
  }
  if (!root.rational)
    if (const std::optional<mpq_class> r = rational_root(root)) {
      root.rational = true;
      root.lower = root.upper = *r;
      root.polynomial = {-r->get_num(), r->get_den()};
    }
  critical_value v;
  v.polynomial = root.polynomial;
  v.lower = root.lower;
  v.upper = root.upper;
  if (root.rational) {
    v.rational_value = root.lower;
    mpq_class m;
    if (is_square(root.lower, &m)) v.mu = m;
  }
  if (v.mu) {
    v.approx = nearest_or_inf(*v.mu);
  } else {
    v.approx = HUGE_VAL;
    for (unsigned bits = 64; bits <= 1u << 14; bits *= 2) {
      const auto [lo, hi] = v.mu_bounds(bits);
      const double a = nearest_or_inf(lo), b = nearest_or_inf(hi);
      if (a == b) {
        v.approx = a;
        break;
      }
      v.approx = a;  // faithful at least; refined further
    }
  }
  return v;
}

critical_value infinite_value() {
  critical_value v;
  v.infinite = true;
  v.approx = HUGE_VAL;
  return v;
}

}  // namespace detail

std::pair<rational, rational> critical_value::mu_bounds(unsigned bits) const {
  if (infinite) throw std::logic_error("critical_value::mu_bounds: the value is infinite");
  if (mu) return {*mu, *mu};
  detail::real_root r{polynomial, lower, upper, rational_value.has_value(), {}};
  // Refine u until its interval is relatively 2^-(bits + 2) narrow.
  for (;;) {
    if (r.rational || r.upper == 0) break;
    const mpq_class width = r.upper - r.lower;
    if (r.lower > 0) {
      mpq_class rel = width / r.lower;
      if (rel == 0 || detail::log2_estimate(rel) < -static_cast<long>(bits) - 3) break;
    }
    detail::bisect(r);
  }
  const auto lo = detail::sqrt_bounds(r.lower, bits + 2).first;
  const auto hi = detail::sqrt_bounds(r.upper, bits + 2).second;
  return {lo, hi};
}

namespace {

/// x > 0 rounded to `digits` significant decimal digits: mantissa and exponent.
std::pair<mpz_class, long> decimal_round(const mpq_class& x, int digits) {
  long e = static_cast<long>(static_cast<double>(detail::log2_estimate(x)) * 0.30102999566398) - 1;
  auto power = [](long k) {
    mpz_class p;
    mpz_ui_pow_ui(p.get_mpz_t(), 10, static_cast<unsigned long>(k < 0 ? -k : k));
    return p;
  };
  for (;;) {
    const long shift = digits - 1 - e;
    mpq_class scaled = x;
    if (shift >= 0) scaled *= mpq_class(power(shift));
    else scaled /= mpq_class(power(-shift));
    // round half up
    mpq_class half = scaled + mpq_class(1, 2);
    mpz_class m;
    mpz_fdiv_q(m.get_mpz_t(), half.get_num_mpz_t(), half.get_den_mpz_t());
    if (m >= power(digits)) {
      ++e;
      continue;
    }
    if (m < power(digits - 1)) {
      --e;
      continue;
    }
    return {m, e};
  }
}

}  // namespace

std::string critical_value::mu_decimal(int digits) const {
  if (infinite) return "inf";
  digits = std::clamp(digits, 1, 10000);
  for (unsigned bits = 64;; bits *= 2) {
    const auto [lo, hi] = mu_bounds(bits + static_cast<unsigned>(digits * 4));
    if (hi == 0) return "0";
    if (lo == 0 && !mu) continue;
    const auto a = decimal_round(lo > 0 ? lo : hi, digits), b = decimal_round(hi, digits);
    if (a == b || bits > (1u << 16)) {
      std::string m = a.first.get_str();
      std::string out = m.substr(0, 1);
      if (m.size() > 1) out += "." + m.substr(1);
      return out + "e" + std::to_string(a.second);
    }
  }
}

double friction_margin(const grasp& g, const critical_friction& c) {
  const critical_value& v = c.force_closure;
  const mpq_class given = c.parameter == friction_parameter::scale ? mpq_class(1) : g.friction_coefficient();
  if (v.infinite) return 0;
  if (v.rational_value && *v.rational_value == 0) return given > 0 ? HUGE_VAL : 0.0;
  if (given == 0) return 0;
  if (v.mu) return detail::nearest_or_inf(given / *v.mu);
  for (unsigned bits = 64;; bits *= 2) {
    const auto [lo, hi] = v.mu_bounds(bits);
    if (lo == 0) continue;
    const double a = detail::nearest_or_inf(given / hi), b = detail::nearest_or_inf(given / lo);
    if (a == b || bits > (1u << 14)) return a;
  }
}

namespace {
int compare_sample(const critical_value& c, double x) {  // sign(x - mu*), exactly
  if (c.infinite) return -1;
  if (!(x > 0)) return (c.rational_value && *c.rational_value == 0 && x == 0) ? 0 : -1;
  const mpq_class q = exact_value(x, "sample");
  const mpq_class u = q * q;
  if (c.rational_value) return sgn(u - *c.rational_value);
  detail::real_root r{c.polynomial, c.lower, c.upper, false, {}};
  for (;;) {
    if (u < r.lower) return -1;
    if (u > r.upper) return 1;
    if (r.rational) return sgn(u - r.lower);
    if (detail::sign_at(r.polynomial, u) == 0) return 0;
    detail::bisect(r);
  }
}
}  // namespace

double probability_normal(const critical_value& c, double mean, double sd) {
  if (c.infinite) return 0;
  if (!(sd > 0)) throw std::invalid_argument("sd: must be > 0");
  return 0.5 * std::erfc((c.approx - mean) / (sd * std::sqrt(2.0)));
}

double probability_uniform(const critical_value& c, double low, double high) {
  if (!(low < high)) throw std::invalid_argument("uniform: low must be < high");
  if (c.infinite) return 0;
  const double p = (high - c.approx) / (high - low);
  return std::clamp(p, 0.0, 1.0);
}

double probability_samples(const critical_value& c, const std::vector<double>& samples) {
  if (samples.empty()) throw std::invalid_argument("samples: empty");
  std::size_t above = 0;
  for (double x : samples) {
    if (!std::isfinite(x)) throw std::invalid_argument("samples: not finite");
    if (compare_sample(c, x) > 0) ++above;
  }
  return static_cast<double>(above) / static_cast<double>(samples.size());
}

}  // namespace concur
