#pragma once
/// @file mp_interval.hpp
/// Closed intervals of MPFR numbers with outward rounding (directed
/// rounding at every step): enough to prove a value nonzero, at any
/// precision.  Used by the critical friction coefficient (critical_events.cpp).

#include <gmpxx.h>
#include <mpfr.h>

namespace concur::detail {

/// A closed interval of MPFR numbers, rounded outwards.
class mp_interval {
 public:
  explicit mp_interval(long prec) {
    mpfr_init2(lo_, prec);
    mpfr_init2(hi_, prec);
  }
  mp_interval(const mp_interval& o) : mp_interval(mpfr_get_prec(o.lo_)) {
    mpfr_set(lo_, o.lo_, MPFR_RNDD);
    mpfr_set(hi_, o.hi_, MPFR_RNDU);
  }
  mp_interval& operator=(const mp_interval& o) {
    if (this == &o) return *this;
    mpfr_set_prec(lo_, mpfr_get_prec(o.lo_));
    mpfr_set_prec(hi_, mpfr_get_prec(o.hi_));
    mpfr_set(lo_, o.lo_, MPFR_RNDD);
    mpfr_set(hi_, o.hi_, MPFR_RNDU);
    return *this;
  }
  ~mp_interval() {
    mpfr_clear(lo_);
    mpfr_clear(hi_);
  }
  static mp_interval of(const mpz_class& z, long prec) {
    mp_interval r(prec);
    mpfr_set_z(r.lo_, z.get_mpz_t(), MPFR_RNDD);
    mpfr_set_z(r.hi_, z.get_mpz_t(), MPFR_RNDU);
    return r;
  }
  static mp_interval between(const mpq_class& a, const mpq_class& b, long prec) {
    mp_interval r(prec);
    mpfr_set_q(r.lo_, a.get_mpq_t(), MPFR_RNDD);
    mpfr_set_q(r.hi_, b.get_mpq_t(), MPFR_RNDU);
    return r;
  }
  friend mp_interval operator+(const mp_interval& a, const mp_interval& b) {
    mp_interval r(mpfr_get_prec(a.lo_));
    mpfr_add(r.lo_, a.lo_, b.lo_, MPFR_RNDD);
    mpfr_add(r.hi_, a.hi_, b.hi_, MPFR_RNDU);
    return r;
  }
  friend mp_interval operator-(const mp_interval& a) {
    mp_interval r(mpfr_get_prec(a.lo_));
    mpfr_neg(r.lo_, a.hi_, MPFR_RNDD);
    mpfr_neg(r.hi_, a.lo_, MPFR_RNDU);
    return r;
  }
  friend mp_interval operator-(const mp_interval& a, const mp_interval& b) { return a + (-b); }
  friend mp_interval operator*(const mp_interval& a, const mp_interval& b) {
    const long prec = mpfr_get_prec(a.lo_);
    mp_interval r(prec);
    mpfr_t t;
    mpfr_init2(t, prec);
    bool first = true;
    for (const auto* x : {&a.lo_, &a.hi_})
      for (const auto* y : {&b.lo_, &b.hi_}) {
        mpfr_mul(t, *x, *y, MPFR_RNDD);
        if (first || mpfr_less_p(t, r.lo_)) mpfr_set(r.lo_, t, MPFR_RNDD);
        mpfr_mul(t, *x, *y, MPFR_RNDU);
        if (first || mpfr_greater_p(t, r.hi_)) mpfr_set(r.hi_, t, MPFR_RNDU);
        first = false;
      }
    mpfr_clear(t);
    return r;
  }
  /// sqrt(max(x, 0)): the radicands are >= 0 at the values named.
  mp_interval sqrt() const {
    mp_interval r(mpfr_get_prec(lo_));
    if (mpfr_sgn(lo_) <= 0) mpfr_set_ui(r.lo_, 0, MPFR_RNDD);
    else mpfr_sqrt(r.lo_, lo_, MPFR_RNDD);
    if (mpfr_sgn(hi_) <= 0) mpfr_set_ui(r.hi_, 0, MPFR_RNDU);
    else mpfr_sqrt(r.hi_, hi_, MPFR_RNDU);
    return r;
  }
  bool contains_zero() const { return mpfr_sgn(lo_) <= 0 && mpfr_sgn(hi_) >= 0; }
  /// +1 or -1 when the interval proves the sign, 0 when it contains zero.
  int sign() const { return mpfr_sgn(lo_) > 0 ? 1 : mpfr_sgn(hi_) < 0 ? -1 : 0; }
  /// a / b for b not containing zero (check contains_zero() first).
  friend mp_interval operator/(const mp_interval& a, const mp_interval& b) {
    mp_interval inverse(mpfr_get_prec(b.lo_));
    mpfr_ui_div(inverse.lo_, 1, b.hi_, MPFR_RNDD);  // 1/x decreases on each side of 0
    mpfr_ui_div(inverse.hi_, 1, b.lo_, MPFR_RNDU);
    return a * inverse;
  }
  /// x 2^e (exact but for MPFR's own exponent range).
  mp_interval times_power_of_two(long e) const {
    mp_interval r(mpfr_get_prec(lo_));
    mpfr_mul_2si(r.lo_, lo_, e, MPFR_RNDD);
    mpfr_mul_2si(r.hi_, hi_, e, MPFR_RNDU);
    return r;
  }
  mpfr_srcptr lo() const { return lo_; }
  mpfr_srcptr hi() const { return hi_; }

 private:
  mpfr_t lo_, hi_;
};

}  // namespace concur::detail
