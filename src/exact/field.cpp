// Exact arithmetic in Q(sqrt D1, sqrt D2, sqrt D3): products, enclosures, the sign.
#include "exact/field.hpp"

#include <CGAL/FPU.h>
#include <CGAL/gmpxx.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include <cassert>

namespace concur::detail {

radicands::radicands(const std::array<mpz_class, 3>& d) {
  for (int m = 0; m < 8; ++m) {
    mpz_class p = 1;
    for (int k = 0; k < 3; ++k)
      if (m & (1 << k)) p *= d[static_cast<std::size_t>(k)];
    product[static_cast<std::size_t>(m)] = to_exact(p);
  }
  std::array<std::pair<double, double>, 3> e;
  for (int k = 0; k < 3; ++k) {
    assert(sgn(d[static_cast<std::size_t>(k)]) >= 0);
    e[static_cast<std::size_t>(k)] = enclose(d[static_cast<std::size_t>(k)], 0);
  }
  CGAL::Protect_FPU_rounding<true> guard;
  for (int k = 0; k < 3; ++k) {
    auto [lo, hi] = e[static_cast<std::size_t>(k)];
    root[static_cast<std::size_t>(k)] = sqrt_upward(interval(lo < 0 ? 0 : lo, hi));
  }
}

namespace {
const radicands* common(const element& a, const element& b) { return a.r ? a.r : b.r; }
}  // namespace

element operator+(const element& a, const element& b) {
  element r;
  r.r = common(a, b);
  for (int m = 0; m < 8; ++m) {
    const bool ia = a.used & (1u << m), ib = b.used & (1u << m);
    if (ia && ib) r.set(m, a.c[m] + b.c[m]);
    else if (ia) r.set(m, a.c[m]);
    else if (ib) r.set(m, b.c[m]);
  }
  return r;
}

element operator-(const element& a) {
  element r;
  r.r = a.r;
  for (int m = 0; m < 8; ++m)
    if (a.used & (1u << m)) r.set(m, -a.c[m]);
  return r;
}

element operator-(const element& a, const element& b) { return a + (-b); }

element operator*(const element& a, const element& b) {
  element r;
  r.r = common(a, b);
  assert(r.r);
  std::array<exact_int, 8> acc{};
  std::uint8_t touched = 0;
  for (int ma = 0; ma < 8; ++ma) {
    if (!(a.used & (1u << ma))) continue;
    for (int mb = 0; mb < 8; ++mb) {
      if (!(b.used & (1u << mb))) continue;
      const int common_mask = ma & mb;
      exact_int t = a.c[ma] * b.c[mb];
      if (common_mask) t = t * r.r->product[common_mask];
      const int m = ma ^ mb;
      if (touched & (1u << m)) acc[m] = acc[m] + t;
      else acc[m] = t;
      touched |= static_cast<std::uint8_t>(1u << m);
    }
  }
  for (int m = 0; m < 8; ++m)
    if (touched & (1u << m)) r.set(m, acc[m]);
  return r;
}

std::pair<double, double> enclose(const mpz_class& z, long shift) {
  // GMP alone (no MPFR on the setup path): |z| = (t + r) 2^e with t the
  // 53-bit truncation in [1/2, 1) and 0 <= r < 2^-53, r = 0 when the bits
  // below t's are zero.  Scaling by 2^(e + shift) is exact for normal results.
  const int s = sgn(z);
  if (s == 0) return {0.0, 0.0};
  long e = 0;
  double t = 0;
  bool exact = false;
  if constexpr (sizeof(mp_limb_t) == 8 && GMP_NAIL_BITS == 0) {
    // From the limbs: the top 64 bits w of |z|, t its first 53, and whether
    // any bit below them is set (the rest of w, of the next limb, of the others).
    const mpz_srcptr p = z.get_mpz_t();
    const long n = std::labs(static_cast<long>(p->_mp_size));
    const mp_limb_t* d = p->_mp_d;
    const int lead = __builtin_clzll(d[n - 1]);
    const std::uint64_t below = n >= 2 ? d[n - 2] : 0;
    const std::uint64_t w = lead == 0 ? d[n - 1] : (d[n - 1] << lead) | (below >> (64 - lead));
    bool sticky = (w & 0x7ff) != 0 || (lead == 0 ? below != 0 : (below << lead) != 0);
    for (long i = 0; i + 2 < n && !sticky; ++i) sticky = d[i] != 0;
    e = 64 * n - lead;
    t = static_cast<double>(w >> 11) * 0x1p-53;  // exact: 53 bits
    exact = !sticky;
  } else {
    t = std::fabs(mpz_get_d_2exp(&e, z.get_mpz_t()));
    const long bits = static_cast<long>(mpz_sizeinbase(z.get_mpz_t(), 2));
    exact = bits <= 53 || static_cast<long>(mpz_scan1(z.get_mpz_t(), 0)) >= bits - 53;
  }
  double lo = t, hi = exact ? t : std::nextafter(t, 2.0);  // magnitudes
  const long k = e + shift;
  constexpr long max_k = 1024, min_normal_k = -1021;  // t 2^k with t in [1/2, 1)
  if (k > max_k) {
    lo = std::numeric_limits<double>::max();
    hi = HUGE_VAL;
  } else if (k < min_normal_k) {
    // Subnormal or zero results: ldexp rounds; widen by one subnormal step.
    lo = std::max(0.0, std::nextafter(std::ldexp(lo, static_cast<int>(std::max(k, -1100L))), 0.0));
    hi = std::nextafter(std::ldexp(hi, static_cast<int>(std::max(k, -1100L))), 1.0);
  } else {
    lo = std::ldexp(lo, static_cast<int>(k));
    hi = std::ldexp(hi, static_cast<int>(k));  // 2^1024 overflows to inf: an upper bound still
    if (std::isinf(lo)) lo = std::numeric_limits<double>::max();
  }
  if (s > 0) return {lo, hi};
  return {-hi, -lo};
}

void evaluate(mpfr_t out, const element& x) {
  mpfr_t term, root;
  mpfr_inits2(mpfr_get_prec(out), term, root, (mpfr_ptr) nullptr);
  mpfr_set_ui(out, 0, MPFR_RNDN);
  for (int m = 0; m < 8; ++m) {
    if (!(x.used & (1u << m))) continue;
    const mpq_class c = static_cast<mpq_class>(x.c[m]);
    mpfr_set_q(term, c.get_mpq_t(), MPFR_RNDN);
    for (int k = 0; k < 3; ++k)
      if (m & (1 << k)) {
        const mpq_class d = static_cast<mpq_class>(x.r->product[1 << k]);
        mpfr_set_q(root, d.get_mpq_t(), MPFR_RNDN);
        mpfr_sqrt(root, root, MPFR_RNDN);
        mpfr_mul(term, term, root, MPFR_RNDN);
      }
    mpfr_add(out, out, term, MPFR_RNDN);
  }
  mpfr_clears(term, root, (mpfr_ptr) nullptr);
}

double approx_ratio(const element& x, const element& y, long shift) {
  mpfr_t a, b;
  mpfr_inits2(1024, a, b, (mpfr_ptr) nullptr);
  evaluate(a, x);
  evaluate(b, y);
  mpfr_div(a, a, b, MPFR_RNDN);
  if (shift >= 0) mpfr_mul_2ui(a, a, static_cast<unsigned long>(shift), MPFR_RNDN);
  else mpfr_div_2ui(a, a, static_cast<unsigned long>(-shift), MPFR_RNDN);
  const double r = mpfr_get_d(a, MPFR_RNDN);
  mpfr_clears(a, b, (mpfr_ptr) nullptr);
  return r;
}

CGAL::Interval_nt<false> enclose(const element& x) {
  std::array<std::pair<double, double>, 8> ci;
  for (int m = 0; m < 8; ++m)
    if (x.used & (1u << m)) ci[m] = CGAL::to_interval(x.c[m]);
  CGAL::Protect_FPU_rounding<true> guard;
  interval sum(0);
  for (int m = 0; m < 8; ++m) {
    if (!(x.used & (1u << m))) continue;
    interval t(ci[m].first, ci[m].second);
    for (int k = 0; k < 3; ++k)
      if (m & (1 << k)) t *= x.r->root[k];
    sum += t;
  }
  return CGAL::Interval_nt<false>(sum.inf(), sum.sup());
}

namespace {

// Sign of x, whose masks use only the variables below `level`.
int sign_below(const element& x, int level) {
  if (x.used == 0) return 0;
  if (x.used == 1) return CGAL::sign(x.c[0]);
  {
    const CGAL::Interval_nt<false> v = enclose(x);
    const uncertain_sign s = interval_sign(interval(v.inf(), v.sup()));
    if (s.is_certain()) return s.value();
  }
  assert(level > 0);
  const int v = level - 1, bit = 1 << v;
  element a, b;
  a.r = b.r = x.r;
  for (int m = 0; m < 8; ++m) {
    if (!(x.used & (1u << m))) continue;
    if (m & bit) b.set(m ^ bit, x.c[m]);
    else a.set(m, x.c[m]);
  }
  if (b.used == 0) return sign_below(a, v);
  const int sa = sign_below(a, v);
  if (CGAL::is_zero(x.r->product[bit])) return sa;  // sqrt(D) = 0
  const int sb = sign_below(b, v);
  if (sb == 0) return sa;
  if (sa == 0 || sa == sb) return sb;
  // sign(a + b sqrt D) = sign(a) * sign(a^2 - b^2 D) when sign(a) = -sign(b).
  element d(x.r, x.r->product[bit]);
  return sa * sign_below(a * a - b * b * d, v);
}

}  // namespace

int sign(const element& x) {
  int level = 0;
  for (int m = 0; m < 8; ++m)
    if (x.used & (1u << m))
      for (int k = 0; k < 3; ++k)
        if (m & (1 << k)) level = std::max(level, k + 1);
  return sign_below(x, level);
}

filtered filter_input(const interval& x, bool& ok) {
  const double lo = x.inf(), hi = x.sup();
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    ok = false;
    return {};
  }
  if (lo == hi) {  // an exact double
    if (lo == 0) return {0, 0, 0};  // exactly zero: no error to count
    // What the general case below gives (r = 0), without its interval arithmetic.
    if (std::fabs(lo) >= 0x1p-60) return {lo, std::fabs(lo), 64};
  }
  double mid = 0.5 * lo + 0.5 * hi;  // any double will do as the centre
  // r >= |x - mid| for every x in [lo, hi] (the intervals round upward).
  const double r = std::max((interval(hi) - interval(mid)).sup(), (interval(mid) - interval(lo)).sup());
  double m = std::max(std::fabs(mid), r * 0x1p44);  // |x - mid| <= 2^-44 m; exact scaling
  if (std::fabs(mid) < 0x1p-60) {
    // Too small for the degree bound: 0 with |x| <= 2^-60 + 2^-44 m <= 2^-44 (m + 2^-16).
    mid = 0;
    m = (interval(m) + interval(0x1p-15)).sup();
  }
  return {mid, m, 64};
}

}  // namespace concur::detail
