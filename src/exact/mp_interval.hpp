#pragma once
/// @file mp_interval.hpp
/// Closed intervals of MPFR numbers with outward rounding (directed
/// rounding at every step): enough to prove a value nonzero, at any
/// precision.  Used by the critical friction coefficient (critical_events.cpp),
/// the certified areas (area.cpp) and the precision ladder's last stage
/// before exact arithmetic (ladder.hpp).

#include <gmpxx.h>
#include <mpfr.h>

#include <cassert>
#include <cstddef>
#include <string>

namespace concur::detail {

/// x as a decimal with 17 significant digits, rounded to nearest
/// ("6.6581693696864714e-421"): the printed form of a value beyond
/// binary64's normal range (docs/cli.md).
inline std::string decimal_of(mpfr_srcptr x) {
  mpfr_exp_t e = 0;
  char* s = mpfr_get_str(nullptr, &e, 10, 17, x, MPFR_RNDN);
  std::string digits(s);
  mpfr_free_str(s);
  std::string sign;
  if (!digits.empty() && digits[0] == '-') {
    sign = "-";
    digits.erase(0, 1);
  }
  return sign + digits.substr(0, 1) + "." + digits.substr(1) + "e" + std::to_string(static_cast<long>(e) - 1);
}

/// A closed interval of MPFR numbers, rounded outwards.  Up to
/// inline_precision bits the ends live inside the object (no allocation: the
/// precision ladder's intervals are made and dropped by the thousand).
class mp_interval {
 public:
  static constexpr long inline_precision = 320;

  /// {0} at 64 bits (a placeholder: frames need default construction).
  mp_interval() : mp_interval(64) {
    mpfr_set_zero(lo_, 1);
    mpfr_set_zero(hi_, 1);
  }
  /// An interval of `prec` bits with no value yet (NaN ends).
  explicit mp_interval(long prec) { init(prec); }
  mp_interval(const mp_interval& o) : mp_interval(mpfr_get_prec(o.lo_)) {
    mpfr_set(lo_, o.lo_, MPFR_RNDD);
    mpfr_set(hi_, o.hi_, MPFR_RNDU);
  }
  mp_interval& operator=(const mp_interval& o) {
    if (this == &o) return *this;
    if (mpfr_get_prec(lo_) != mpfr_get_prec(o.lo_)) {
      release();
      init(mpfr_get_prec(o.lo_));
    }
    mpfr_set(lo_, o.lo_, MPFR_RNDD);
    mpfr_set(hi_, o.hi_, MPFR_RNDU);
    return *this;
  }
  ~mp_interval() { release(); }
  /// [RD(z), RU(z)]: one conversion, RU(z) being RD(z)'s successor when
  /// RD(z) != z.
  static mp_interval of(const mpz_class& z, long prec) {
    mp_interval r(prec);
    const int t = mpfr_set_z(r.lo_, z.get_mpz_t(), MPFR_RNDD);
    mpfr_set(r.hi_, r.lo_, MPFR_RNDU);  // exact: the same precision
    if (t != 0) mpfr_nextabove(r.hi_);
    return r;
  }
  /// a + b (sign > 0) or a - b (sign < 0) into this interval, at a's
  /// precision, each end rounded outward: no temporary (this interval is
  /// neither a nor b: the upper end reads b after the lower one is written).
  void assign_sum(const mp_interval& a, const mp_interval& b, int sign) {
    assert(this != &a && this != &b);
    const long prec = mpfr_get_prec(a.lo_);
    if (mpfr_get_prec(lo_) != prec) {
      release();
      init(prec);
    }
    if (sign > 0) {
      mpfr_add(lo_, a.lo_, b.lo_, MPFR_RNDD);
      mpfr_add(hi_, a.hi_, b.hi_, MPFR_RNDU);
    } else {
      mpfr_sub(lo_, a.lo_, b.hi_, MPFR_RNDD);
      mpfr_sub(hi_, a.hi_, b.lo_, MPFR_RNDU);
    }
  }
  /// Times 2^e in place (exact but for MPFR's own exponent range).
  void scale_by_power_of_two(long e) {
    mpfr_mul_2si(lo_, lo_, e, MPFR_RNDD);
    mpfr_mul_2si(hi_, hi_, e, MPFR_RNDU);
  }
  static mp_interval between(const mpq_class& a, const mpq_class& b, long prec) {
    mp_interval r(prec);
    mpfr_set_q(r.lo_, a.get_mpq_t(), MPFR_RNDD);
    mpfr_set_q(r.hi_, b.get_mpq_t(), MPFR_RNDU);
    return r;
  }
  friend mp_interval operator+(const mp_interval& a, const mp_interval& b) {
    mp_interval r(mpfr_get_prec(a.lo_));
    r.assign_sum(a, b, 1);
    return r;
  }
  friend mp_interval operator-(const mp_interval& a) {
    mp_interval r(mpfr_get_prec(a.lo_));
    mpfr_neg(r.lo_, a.hi_, MPFR_RNDD);
    mpfr_neg(r.hi_, a.lo_, MPFR_RNDU);
    return r;
  }
  friend mp_interval operator-(const mp_interval& a, const mp_interval& b) {
    mp_interval r(mpfr_get_prec(a.lo_));
    r.assign_sum(a, b, -1);  // [lo_a - hi_b, hi_a - lo_b]: a + (-b) without the negation
    return r;
  }
  friend mp_interval operator*(const mp_interval& a, const mp_interval& b) {
    const long prec = mpfr_get_prec(a.lo_);
    mp_interval r(prec);
    // Each factor of one sign: two products.  With `near` the end nearer 0
    // and `far` the other, a positive product is [near near, far far], a
    // negative one [far far, near near].
    const int sa = mpfr_sgn(a.lo_) >= 0 ? 1 : mpfr_sgn(a.hi_) <= 0 ? -1 : 0;
    const int sb = mpfr_sgn(b.lo_) >= 0 ? 1 : mpfr_sgn(b.hi_) <= 0 ? -1 : 0;
    if (sa != 0 && sb != 0 && !mpfr_nan_p(a.lo_) && !mpfr_nan_p(b.lo_)) {
      const mpfr_t &near_a = sa > 0 ? a.lo_ : a.hi_, &far_a = sa > 0 ? a.hi_ : a.lo_;
      const mpfr_t &near_b = sb > 0 ? b.lo_ : b.hi_, &far_b = sb > 0 ? b.hi_ : b.lo_;
      const bool positive = sa == sb;
      mpfr_mul(r.lo_, positive ? near_a : far_a, positive ? near_b : far_b, MPFR_RNDD);
      mpfr_mul(r.hi_, positive ? far_a : near_a, positive ? far_b : near_b, MPFR_RNDU);
      return r;
    }
    mp_interval t(prec);  // t.lo_ as scratch
    bool first = true;
    for (const auto* x : {&a.lo_, &a.hi_})
      for (const auto* y : {&b.lo_, &b.hi_}) {
        mpfr_mul(t.lo_, *x, *y, MPFR_RNDD);
        if (first || mpfr_less_p(t.lo_, r.lo_)) mpfr_set(r.lo_, t.lo_, MPFR_RNDD);
        mpfr_mul(t.lo_, *x, *y, MPFR_RNDU);
        if (first || mpfr_greater_p(t.lo_, r.hi_)) mpfr_set(r.hi_, t.lo_, MPFR_RNDU);
        first = false;
      }
    return r;
  }
  /// sqrt(max(x, 0)): the radicands are >= 0 at the values named.
  mp_interval sqrt() const {
    mp_interval r(mpfr_get_prec(lo_));
    if (mpfr_sgn(lo_) > 0 && mpfr_equal_p(lo_, hi_)) {  // one root, its upper end the next number
      if (mpfr_sqrt(r.lo_, lo_, MPFR_RNDD) == 0) mpfr_set(r.hi_, r.lo_, MPFR_RNDU);
      else {
        mpfr_set(r.hi_, r.lo_, MPFR_RNDU);
        mpfr_nextabove(r.hi_);
      }
      return r;
    }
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
  long precision() const { return mpfr_get_prec(lo_); }
  mpfr_srcptr lo() const { return lo_; }
  /// The lower end as scratch space (callers that use an interval as
  /// allocation-free temporary storage).
  mpfr_ptr lo_mut() { return lo_; }
  mpfr_srcptr hi() const { return hi_; }

 private:
  static constexpr std::size_t inline_limbs = (inline_precision + GMP_NUMB_BITS - 1) / GMP_NUMB_BITS;
  void init(long prec) {
    inline_ = prec <= inline_precision;
    if (!inline_) {
      mpfr_init2(lo_, prec);
      mpfr_init2(hi_, prec);
      return;
    }
    mpfr_custom_init(limbs_[0], prec);
    mpfr_custom_init(limbs_[1], prec);
    mpfr_custom_init_set(lo_, MPFR_NAN_KIND, 0, prec, limbs_[0]);
    mpfr_custom_init_set(hi_, MPFR_NAN_KIND, 0, prec, limbs_[1]);
  }
  void release() {
    if (inline_) return;  // nothing allocated
    mpfr_clear(lo_);
    mpfr_clear(hi_);
  }
  mpfr_t lo_, hi_;
  mp_limb_t limbs_[2][inline_limbs];
  bool inline_ = false;
};

}  // namespace concur::detail
