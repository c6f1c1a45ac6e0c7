// Real root isolation for the critical friction coefficient: CGAL's
// Algebraic_kernel_d_1 (Descartes' method over CORE integers; the kernel
// over Gmpz needs MPFI, which Debian's CGAL is not built with).  The one
// translation unit that includes the algebraic kernel (~20 s to compile).
#include "cgal_core_quiet.hpp"  // first: CORE writes no file and ends no process

#include <CGAL/Algebraic_kernel_d_1.h>
#include <CGAL/CORE_BigInt.h>
#include <CGAL/CORE_BigRat.h>

#include <algorithm>
#include <utility>

#include "exact/roots.hpp"

namespace concur::detail {
namespace {

using kernel = CGAL::Algebraic_kernel_d_1<CORE::BigInt>;
using polynomial_1 = kernel::Polynomial_1;
using algebraic = kernel::Algebraic_real_1;

mpq_class to_mpq(const CORE::BigRat& q) { return mpq_class(q.get_mp()); }

int_polynomial to_ints(const polynomial_1& p) {
  int_polynomial out;
  for (int k = 0; k <= p.degree(); ++k) out.emplace_back(p[k].get_mp());
  // Primitive with a positive leading coefficient: the same roots.
  mpz_class g = 0;
  for (const mpz_class& c : out) mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), c.get_mpz_t());
  if (g != 0) {
    if (out.back() < 0) g = -g;
    for (mpz_class& c : out) mpz_divexact(c.get_mpz_t(), c.get_mpz_t(), g.get_mpz_t());
  }
  return out;
}

}  // namespace

std::vector<real_root> real_roots(const std::vector<int_polynomial>& polynomials, const mpq_class& at_least) {
  const kernel ak;
  const auto compare = ak.compare_1_object();
  const algebraic floor_value(CORE::BigRat(at_least.get_mpq_t()));
  std::vector<std::pair<algebraic, int>> found;
  for (std::size_t i = 0; i < polynomials.size(); ++i) {
    const int_polynomial& c = polynomials[i];
    if (c.size() < 2) continue;
    if (c.size() == 2) {  // linear: the rational root -c0 / c1, without isolation
      mpq_class root(-c[0], c[1]);
      root.canonicalize();
      const algebraic x(CORE::BigRat(root.get_mpq_t()));
      if (compare(x, floor_value) != CGAL::SMALLER) found.emplace_back(x, static_cast<int>(i));
      continue;
    }
    std::vector<CORE::BigInt> coefficients;
    for (const mpz_class& z : c) coefficients.emplace_back(z.get_mpz_t());
    const polynomial_1 p(coefficients.begin(), coefficients.end());
    if (p.degree() < 1) continue;
    std::vector<std::pair<algebraic, kernel::Multiplicity_type>> roots;
    ak.solve_1_object()(p, std::back_inserter(roots));
    for (auto& r : roots)
      if (compare(r.first, floor_value) != CGAL::SMALLER) found.emplace_back(r.first, static_cast<int>(i));
  }
  // Sorted by the exact values; disjoint isolating intervals decide most
  // comparisons without CGAL's (which refines, or takes a gcd for equal roots).
  struct keyed {
    algebraic x;
    int source;
    mpq_class low, high;
  };
  std::vector<keyed> keys;
  keys.reserve(found.size());
  for (auto& [x, source] : found) {
    if (x.is_rational()) {
      const mpq_class v = to_mpq(x.rational());
      keys.push_back({x, source, v, v});
    } else {
      keys.push_back({x, source, to_mpq(x.low()), to_mpq(x.high())});
    }
  }
  std::sort(keys.begin(), keys.end(), [&](const keyed& a, const keyed& b) {
    if (a.high < b.low) return true;
    if (b.high < a.low) return false;
    return compare(a.x, b.x) == CGAL::SMALLER;
  });
  found.clear();
  std::vector<bool> apart;  // apart[k]: keys k-1 and k have disjoint intervals (so differ)
  for (std::size_t k = 0; k < keys.size(); ++k) {
    apart.push_back(k > 0 && keys[k - 1].high < keys[k].low);
    found.emplace_back(std::move(keys[k].x), keys[k].source);
  }
  std::vector<real_root> out;
  std::vector<algebraic> values;
  for (std::size_t k = 0; k < found.size(); ++k) {
    const algebraic& x = found[k].first;
    const int source = found[k].second;
    // Equal to the last distinct value?  Not when the intervals are apart.
    if (!values.empty() && !apart[k] && compare(values.back(), x) == CGAL::EQUAL) {
      real_root& last = out.back();
      if (std::find(last.sources.begin(), last.sources.end(), source) == last.sources.end())
        last.sources.push_back(source);
      // Keep the simplest description: a rational one, else the lowest degree.
      if (!last.rational && (x.is_rational() || x.polynomial().degree() + 1 < static_cast<int>(last.polynomial.size()))) {
        values.back() = x;
      } else {
        continue;
      }
    } else {
      values.push_back(x);
      out.emplace_back();
      out.back().sources.push_back(source);
    }
    real_root& r = out.back();
    const algebraic& v = values.back();
    if (v.is_rational()) {
      r.rational = true;
      r.lower = r.upper = to_mpq(v.rational());
      // The monic-free linear polynomial den * x - num.
      r.polynomial = {-mpz_class(r.lower.get_num()), mpz_class(r.lower.get_den())};
    } else {
      r.rational = false;
      r.polynomial = to_ints(v.polynomial());
      r.lower = to_mpq(v.low());
      r.upper = to_mpq(v.high());
      if (r.polynomial.size() == 2) {  // a linear polynomial: the root is rational after all
        r.rational = true;
        r.lower = mpq_class(-r.polynomial[0], r.polynomial[1]);
        r.lower.canonicalize();
        r.upper = r.lower;
      }
    }
  }
  return out;
}

int_polynomial squarefree(const int_polynomial& p) {
  std::vector<CORE::BigInt> coefficients;
  for (const mpz_class& z : p) coefficients.emplace_back(z.get_mpz_t());
  const polynomial_1 q(coefficients.begin(), coefficients.end());
  return to_ints(kernel().make_square_free_1_object()(q));
}

int sign_at(const int_polynomial& p, const mpq_class& x) {
  // Horner over the common denominator: q^d p(n/q) = sum c_k n^k q^(d-k).
  if (p.empty()) return 0;
  const mpz_class& n = x.get_num();
  const mpz_class& q = x.get_den();
  mpz_class acc = p.back(), qpow = 1;
  for (std::size_t k = p.size() - 1; k-- > 0;) {
    qpow *= q;
    acc = acc * n + p[k] * qpow;
  }
  return sgn(acc);
}

void bisect(real_root& r) {
  if (r.rational || r.lower == r.upper) return;
  const mpq_class mid = (r.lower + r.upper) / 2;
  const int s_mid = sign_at(r.polynomial, mid);
  if (s_mid == 0) {
    r.lower = r.upper = mid;
    r.rational = true;
    return;
  }
  const int s_low = sign_at(r.polynomial, r.lower);
  if (s_low == 0) {
    r.upper = mid;  // the root is the lower end itself; keep it inside
    return;
  }
  if (s_low != s_mid) r.upper = mid;
  else r.lower = mid;
}

}  // namespace concur::detail
