// The frames of the precision ladder: the exact frame, scaled as the
// interval frame, in MPFR intervals (mp_interval.hpp), and from those the
// inputs of the double-word stage (double_word.hpp).
#include "exact/ladder.hpp"

#include "exact/planar.hpp"

#include <mpfr.h>

#include <algorithm>
#include <cmath>

namespace concur::detail {

namespace {

/// The double-word input of a real x known to lie in the MPFR interval v
/// (double_word.hpp's conditions): h = RN(lo), l = RN(lo - h) (exact: lo -
/// h fits in lo's bits), so |x - (h + l)| <= w + 2^-105 |h| with w >=
/// hi - lo: double_word_input with that error, rounded up.  Rounding to
/// nearest.
double_word to_input(const mp_interval& v, bool& ok) {
  if (mpfr_zero_p(v.lo()) && mpfr_zero_p(v.hi())) return {0, 0, 0, 0, 0};  // exactly zero
  if (!mpfr_number_p(v.lo()) || !mpfr_number_p(v.hi())) {
    ok = false;
    return {};
  }
  // From the lower end c = lo (no allocation: the scratch interval's ends
  // live inside it).
  mp_interval scratch(v.precision());
  mpfr_sub(scratch.lo_mut(), v.hi(), v.lo(), MPFR_RNDU);
  const double width = mpfr_get_d(scratch.lo_mut(), MPFR_RNDU);
  const double h = mpfr_get_d(v.lo(), MPFR_RNDN);  // beyond 2^800, double_word_input refuses it
  mpfr_sub_d(scratch.lo_mut(), v.lo(), h, MPFR_RNDN);  // exact: lo - h fits in lo's bits
  const double l = mpfr_get_d(scratch.lo_mut(), MPFR_RNDN);
  return double_word_input(h, l, (width + std::fabs(h) * 0x1p-105) * (1 + 0x1p-52), ok);
}

/// The double-word input of a real x known to lie in the ball b (|x - (hi +
/// lo)| <= r): double_word_input(hi, lo, r).  An exact-zero ball is the
/// exact zero it stands for (dw_ball.hpp).  Rounding to nearest.
double_word to_input(const dw_ball& b, bool& ok) {
  if (b.exact_zero()) return {0, 0, 0, 0, 0};
  if (!b.finite()) {
    ok = false;
    return {};
  }
  return double_word_input(b.hi, b.lo, b.r, ok);
}

template <class T>
bool double_word_frame_of(const frame<T>& from, frame<double_word>& out) {
  bool ok = true;
  const nearest_rounding nearest;  // the magnitudes' products
  for (int i = 0; i < 3; ++i) {
    out.apex[i] = {to_input(from.apex[i].x, ok), to_input(from.apex[i].y, ok)};
    for (int sd = 0; sd < 2; ++sd) out.dir[i][sd] = {to_input(from.dir[i][sd].x, ok), to_input(from.dir[i][sd].y, ok)};
  }
  return ok;
}

}  // namespace

bool make_double_word_frame(const frame<dw_ball>& from, frame<double_word>& out) {
  return double_word_frame_of(from, out);
}

bool make_double_word_frame(const frame<mp_interval>& from, frame<double_word>& out) {
  return double_word_frame_of(from, out);
}

void make_mp_frame(const planar_data& data, frame<mp_interval>& out) {
  const long p = ladder_precision;
  const mp_interval zero = mp_interval::of(mpz_class(0), p);
  const long ab = data.apex_exponent();
  for (int i = 0; i < 3; ++i) {
    const std::array<mpz_class, 2>& a = data.apex(i);
    for (std::size_t k = 0; k < 2; ++k) {
      mp_interval& c = k == 0 ? out.apex[i].x : out.apex[i].y;
      c = mp_interval::of(a[k], p);
      c.scale_by_power_of_two(-ab);
    }
  }
  for (int i = 0; i < 3; ++i) {
    const sector_exact& se = data.exact_sector(i);
    if (!se.exists) {
      out.dir[i] = {vec2<mp_interval>{zero, zero}, vec2<mp_interval>{zero, zero}};
      continue;
    }
    const long g = data.direction_exponent(i);
    const mp_interval root = mp_interval::of(se.d, p).sqrt();
    // s +- sqrt(d) w, coordinate by coordinate (each product once for both sides).
    for (std::size_t k = 0; k < 2; ++k) {
      const mp_interval rw = root * mp_interval::of(se.w[k], p);
      const mp_interval s = mp_interval::of(se.s[k], p);
      mp_interval& m = k == 0 ? out.dir[i][minus].x : out.dir[i][minus].y;
      mp_interval& q = k == 0 ? out.dir[i][plus].x : out.dir[i][plus].y;
      m.assign_sum(s, rw, -1);
      q.assign_sum(s, rw, 1);
      m.scale_by_power_of_two(-g);
      q.scale_by_power_of_two(-g);
    }
  }
}

}  // namespace concur::detail
