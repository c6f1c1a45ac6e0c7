// Exact polynomial and rational arithmetic for the critical friction
// coefficient (exact/polynomial.hpp).
#include "exact/polynomial.hpp"

#include <algorithm>

namespace concur::detail::poly {

// ---------------------------------------------------------------------------
// Polynomials in u with integer coefficients, and expressions multilinear in
// t_1, t_2, t_3 (t_i = sqrt(R_i(u))) over them: entry m holds the coefficient
// of prod_{i in m} t_i (m a 3-bit mask).

void trim(upoly& p) {
  while (!p.empty() && p.back() == 0) p.pop_back();
}
upoly mul(const upoly& a, const upoly& b) {
  if (a.empty() || b.empty()) return {};
  upoly r(a.size() + b.size() - 1, mpz_class(0));
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != 0)
      for (std::size_t j = 0; j < b.size(); ++j) mpz_addmul(r[i + j].get_mpz_t(), a[i].get_mpz_t(), b[j].get_mpz_t());
  trim(r);
  return r;
}
void add_to(upoly& a, const upoly& b, bool negate) {
  if (a.size() < b.size()) a.resize(b.size(), mpz_class(0));
  for (std::size_t i = 0; i < b.size(); ++i)
    if (negate) a[i] -= b[i];
    else a[i] += b[i];
  trim(a);
}

multilinear ml_mul(const multilinear& x, const multilinear& y, const std::array<upoly, 3>& radicand) {
  multilinear r;
  for (unsigned m = 0; m < 8; ++m) {
    if (x[m].empty()) continue;
    for (unsigned n = 0; n < 8; ++n) {
      if (y[n].empty()) continue;
      upoly term = mul(x[m], y[n]);
      for (int i = 0; i < 3; ++i)
        if ((m & n) & (1u << i)) term = mul(term, radicand[static_cast<std::size_t>(i)]);  // t_i^2 = R_i(u)
      add_to(r[m ^ n], term);
    }
  }
  return r;
}
/// x over the gcd of its coefficients (a positive factor: the same zeros).
static void remove_content(multilinear& x) {
  mpz_class g = 0;
  for (const upoly& p : x)
    for (const mpz_class& c : p) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), c.get_mpz_t());
  if (g > 1)
    for (upoly& p : x)
      for (mpz_class& c : p) mpz_divexact(c.get_mpz_t(), c.get_mpz_t(), g.get_mpz_t());
}
/// x^2, multilinear again (t_j^2 = R_j): each product of two entries once.
static multilinear ml_square(const multilinear& x, const std::array<upoly, 3>& radicand) {
  multilinear r;
  for (unsigned m = 0; m < 8; ++m) {
    if (x[m].empty()) continue;
    for (unsigned n = m; n < 8; ++n) {
      if (x[n].empty()) continue;
      upoly term = mul(x[m], x[n]);
      if (n != m)
        for (mpz_class& c : term) c <<= 1;
      for (int i = 0; i < 3; ++i)
        if ((m & n) & (1u << i)) term = mul(term, radicand[static_cast<std::size_t>(i)]);
      add_to(r[m ^ n], term);
    }
  }
  return r;
}
/// x times its conjugate in t_i: free of t_i (up to a positive factor).
/// With x = A + t_i B: A^2 - R_i B^2.
multilinear norm_in(const multilinear& x, int i, const std::array<upoly, 3>& radicand) {
  multilinear a, b;
  const unsigned bit = 1u << i;
  for (unsigned m = 0; m < 8; ++m) {
    if (m & bit) b[m ^ bit] = x[m];
    else a[m] = x[m];
  }
  multilinear r = ml_square(a, radicand);
  const multilinear b2 = ml_square(b, radicand);
  for (unsigned m = 0; m < 8; ++m)
    if (!b2[m].empty()) add_to(r[m], mul(b2[m], radicand[static_cast<std::size_t>(i)]), true);
  remove_content(r);
  return r;
}
/// alpha + t_i beta.
multilinear linear_in(int i, const mpz_class& alpha, const mpz_class& beta) {
  multilinear r;
  if (alpha != 0) r[0] = {alpha};
  if (beta != 0) r[1u << i] = {beta};
  return r;
}

/// Primitive, positive leading coefficient; (u + 1) factors removed (the
/// circular points u = -1: never a critical value).
int_polynomial normalised(upoly z) {
  trim(z);
  if (z.empty()) return {};
  for (;;) {  // synthetic division by (u + 1) while exact
    if (z.size() < 2) break;
    int_polynomial q(z.size() - 1);
    // q_{d-1} = z_d, q_{k-1} = z_k - q_k; the remainder is z_0 - q_0.
    const std::size_t d = z.size() - 1;
    q[d - 1] = z[d];
    for (std::size_t k = d - 1; k >= 1; --k) q[k - 1] = z[k] - q[k];
    if (z[0] - q[0] != 0) break;
    z = std::move(q);
  }
  mpz_class g = 0;
  for (const mpz_class& c : z) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), c.get_mpz_t());
  if (z.back() < 0) g = -g;
  for (mpz_class& c : z) mpz_divexact(c.get_mpz_t(), c.get_mpz_t(), g.get_mpz_t());
  return z;
}

// ---------------------------------------------------------------------------
// Exact helpers on rationals.

long log2_estimate(const mpq_class& x) {  // within 1 of log2 |x|, x != 0
  return static_cast<long>(mpz_sizeinbase(x.get_num_mpz_t(), 2)) - static_cast<long>(mpz_sizeinbase(x.get_den_mpz_t(), 2));
}

/// Rationals lo <= sqrt(x) <= hi, hi - lo = 2^-k with k ~ bits - log2(sqrt x).
std::pair<mpq_class, mpq_class> sqrt_bounds(const mpq_class& x, unsigned bits) {
  if (x <= 0) return {mpq_class(0), mpq_class(0)};
  const long k = static_cast<long>(bits) + 4 - log2_estimate(x) / 2;
  mpz_class scaled = x.get_num();
  mpz_class den = x.get_den();
  if (k >= 0) scaled <<= static_cast<mp_bitcnt_t>(2 * k);
  else den <<= static_cast<mp_bitcnt_t>(-2 * k);
  mpz_class n;
  mpz_fdiv_q(n.get_mpz_t(), scaled.get_mpz_t(), den.get_mpz_t());
  mpz_class root;
  mpz_sqrt(root.get_mpz_t(), n.get_mpz_t());
  mpq_class lo(root), hi(root + 1);
  if (k >= 0) {
    mpq_div_2exp(lo.get_mpq_t(), lo.get_mpq_t(), static_cast<mp_bitcnt_t>(k));
    mpq_div_2exp(hi.get_mpq_t(), hi.get_mpq_t(), static_cast<mp_bitcnt_t>(k));
  } else {
    mpq_mul_2exp(lo.get_mpq_t(), lo.get_mpq_t(), static_cast<mp_bitcnt_t>(-k));
    mpq_mul_2exp(hi.get_mpq_t(), hi.get_mpq_t(), static_cast<mp_bitcnt_t>(-k));
  }
  return {lo, hi};
}

bool is_square(const mpq_class& x, mpq_class* root) {
  if (x < 0) return false;
  if (!mpz_perfect_square_p(x.get_num_mpz_t()) || !mpz_perfect_square_p(x.get_den_mpz_t())) return false;
  mpz_class a, b;
  mpz_sqrt(a.get_mpz_t(), x.get_num_mpz_t());
  mpz_sqrt(b.get_mpz_t(), x.get_den_mpz_t());
  *root = mpq_class(a, b);
  root->canonicalize();
  return true;
}

/// The simplest rational (smallest denominator, then numerator) in the open
/// interval (lo, hi), 0 <= lo < hi (continued fractions).
mpq_class simplest_between(const mpq_class& lo, const mpq_class& hi) {
  // Over integer pairs (no gcd on the way): lo = a/b, hi = c/d.
  mpz_class a = lo.get_num(), b = lo.get_den(), c = hi.get_num(), d = hi.get_den();
  // Convergents h/k of the continued fraction [t0; t1, ...].
  mpz_class h = 1, h1 = 0, k = 0, k1 = 1, fl, t, r;
  auto push = [&](const mpz_class& term) {
    t = term * h + h1;
    h1 = h;
    h = t;
    t = term * k + k1;
    k1 = k;
    k = t;
  };
  for (;;) {  // x = fl + 1 / x', x' in (1 / (hi - fl), 1 / (lo - fl))
    mpz_fdiv_q(fl.get_mpz_t(), a.get_mpz_t(), b.get_mpz_t());
    if ((fl + 1) * d < c) {  // an integer lies inside
      push(fl + 1);
      break;
    }
    push(fl);
    const mpz_class ra = a - fl * b, rc = c - fl * d;  // lo - fl = ra / b, hi - fl = rc / d
    if (ra == 0) {  // x' in (d / rc, inf)
      mpz_fdiv_q(r.get_mpz_t(), d.get_mpz_t(), rc.get_mpz_t());
      push(r + 1);
      break;
    }
    a = d;  // next lo = d / rc
    c = b;  // next hi = b / ra
    b = rc;
    d = ra;
  }
  mpq_class x(h, k);  // convergents are in lowest terms
  return x;
}

/// p(x) and p'(x) in MPFR at the precision of x.
void evaluate(const int_polynomial& p, const mpfr_t x, mpfr_t value, mpfr_t derivative) {
  mpfr_set_ui(value, 0, MPFR_RNDN);
  mpfr_set_ui(derivative, 0, MPFR_RNDN);
  for (std::size_t k = p.size(); k-- > 0;) {
    mpfr_mul(derivative, derivative, x, MPFR_RNDN);
    mpfr_add(derivative, derivative, value, MPFR_RNDN);
    mpfr_mul(value, value, x, MPFR_RNDN);
    mpfr_add_z(value, value, p[k].get_mpz_t(), MPFR_RNDN);
  }
}

/// Descartes' rule of signs on (a, b), 0 <= a < b: the sign variations of
/// (1 + x)^d p((a + b x) / (1 + x)), an upper bound on the number of roots of
/// p in the open interval (with their multiplicities) of the same parity.
/// 0 proves there is none.  Exact (integer Taylor shifts).
int sign_variations(const int_polynomial& p, const mpq_class& a, const mpq_class& b) {
  const std::size_t d = p.size() - 1;
  const mpz_class& an = a.get_num();
  const mpz_class& ad = a.get_den();
  // P1(z) = ad^d p(z / ad), then P2(z) = P1(z + an) = ad^d p(a + z / ad).
  std::vector<mpz_class> c(p.size());
  mpz_class power = 1;
  for (std::size_t k = d + 1; k-- > 0;) {
    c[k] = p[k] * power;
    power *= ad;
  }
  if (an != 0)
    for (std::size_t i = 0; i < d; ++i)
      for (std::size_t j = d; j-- > i;) mpz_addmul(c[j].get_mpz_t(), an.get_mpz_t(), c[j + 1].get_mpz_t());
  // u in (a, b) <=> z in (0, H), H = ad (b - a) = hn / hd; R(y) = hd^d P2(H y).
  mpq_class h = ad * (b - a);
  h.canonicalize();
  const mpz_class& hn = h.get_num();
  const mpz_class& hd = h.get_den();
  mpz_class up = 1, down = 1;
  for (std::size_t k = 0; k <= d; ++k) {
    c[k] *= up;
    up *= hn;
  }
  for (std::size_t k = d + 1; k-- > 0;) {
    c[k] *= down;
    down *= hd;
  }
  // T(x) = (1 + x)^d R(1 / (1 + x)): reversed, then shifted by 1.
  std::reverse(c.begin(), c.end());
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = d; j-- > i;) c[j] += c[j + 1];
  int changes = 0, last = 0;
  for (const mpz_class& x : c) {
    const int sg = sgn(x);
    if (sg == 0) continue;
    if (last != 0 && sg != last) ++changes;
    last = sg;
  }
  return changes;
}

/// A rational bound above every real root of p (Cauchy: 1 + max |c_k / c_d|).
mpq_class root_bound(const int_polynomial& p) {
  mpq_class m = 0;
  for (std::size_t k = 0; k + 1 < p.size(); ++k) m = std::max(m, mpq_class(abs(p[k]), abs(p.back())));
  return m + 1;
}

/// Narrows an isolated root's interval to about 2^-bits relative: Newton's
/// method in MPFR proposes, and exact signs of the polynomial at the new ends
/// (a sign change inside the isolating interval) certify; unchanged when
/// they do not.
void tighten(real_root& x, long bits) {
  const int_polynomial& p = x.polynomial;
  mpfr_t z, v, d, t;
  mpfr_inits2(bits + 64, z, v, d, t, static_cast<mpfr_ptr>(nullptr));
  const mpq_class mid = (x.lower + x.upper) / 2;
  mpfr_set_q(z, mid.get_mpq_t(), MPFR_RNDN);
  for (int step = 0; step < 40; ++step) {
    evaluate(p, z, v, d);
    if (mpfr_zero_p(d) || !mpfr_number_p(v)) break;
    mpfr_div(t, v, d, MPFR_RNDN);
    mpfr_sub(z, z, t, MPFR_RNDN);
    if (mpfr_zero_p(t) || mpfr_get_exp(t) < mpfr_get_exp(z) - bits) break;
  }
  mpq_class c;
  mpfr_get_q(c.get_mpq_t(), z);
  mpq_class r = abs(c) / mpq_class(mpz_class(1) << static_cast<mp_bitcnt_t>(bits));
  mpfr_clears(z, v, d, t, static_cast<mpfr_ptr>(nullptr));
  if (r == 0) return;
  const mpq_class lo = c - r, hi = c + r;
  if (lo < x.lower || hi > x.upper) return;
  const int a = sign_at(p, lo), b = sign_at(p, hi);
  if (a != 0 && b != 0 && a != b) {
    x.lower = lo;
    x.upper = hi;
  }
}

}  // namespace concur::detail::poly
