#pragma once
/// @file polynomial.hpp
/// Exact arithmetic for the critical friction coefficient
/// (docs/critical-friction.md): integer polynomials in u = mu^2, expressions
/// multilinear in t_1, t_2, t_3 (t_i = sqrt(R_i(u))) over them and their
/// norms, Descartes' rule of signs on an interval, and rationals near square
/// roots.  Exact throughout (MPFR only proposes: evaluate feeds Newton's
/// method, whose results are checked exactly by the callers).

#include <gmpxx.h>
#include <mpfr.h>

#include <array>
#include <utility>
#include <vector>

#include "exact/roots.hpp"

namespace concur::detail::poly {

using upoly = int_polynomial;

/// Polynomial arithmetic (no trailing zero coefficients).
void trim(upoly& p);
upoly mul(const upoly& a, const upoly& b);
void add_to(upoly& a, const upoly& b, bool negate = false);

/// Entry m holds the coefficient of prod_{i in m} t_i (m a 3-bit mask).
using multilinear = std::array<upoly, 8>;
multilinear ml_mul(const multilinear& x, const multilinear& y, const std::array<upoly, 3>& radicand);
/// x times its conjugate in t_i: free of t_i (up to a positive factor).
multilinear norm_in(const multilinear& x, int i, const std::array<upoly, 3>& radicand);
/// alpha + t_i beta.
multilinear linear_in(int i, const mpz_class& alpha, const mpz_class& beta);
/// Primitive, positive leading coefficient; (u + 1) factors removed.
int_polynomial normalised(upoly z);

/// Within 1 of log2 |x|, x != 0.
long log2_estimate(const mpq_class& x);
/// Rationals lo <= sqrt(x) <= hi about 2^-bits apart relatively.
std::pair<mpq_class, mpq_class> sqrt_bounds(const mpq_class& x, unsigned bits);
/// Whether x is the square of a rational, then *root = sqrt(x).
bool is_square(const mpq_class& x, mpq_class* root);
/// The simplest rational (smallest denominator, then numerator) in the open
/// interval (lo, hi), 0 <= lo < hi.
mpq_class simplest_between(const mpq_class& lo, const mpq_class& hi);

/// p(x) and p'(x) in MPFR at the precision of x (a proposal, never a decision).
void evaluate(const int_polynomial& p, const mpfr_t x, mpfr_t value, mpfr_t derivative);
/// Descartes' rule of signs on (a, b), 0 <= a < b: 0 proves no root there.
int sign_variations(const int_polynomial& p, const mpq_class& a, const mpq_class& b);
/// A rational bound above every real root of p.
mpq_class root_bound(const int_polynomial& p);
/// Narrows an isolated root's interval to about 2^-bits relative (Newton
/// proposes, exact signs certify; unchanged when they do not).
void tighten(real_root& x, long bits);

}  // namespace concur::detail::poly
