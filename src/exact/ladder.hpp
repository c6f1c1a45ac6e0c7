#pragma once
/// @file ladder.hpp
/// The frames of the precision ladder between the double interval and exact
/// arithmetic (sign_oracle): the grasp's exact frame, scaled as its interval
/// frame (planar_data::interval_frame), in MPFR intervals of ladder_precision
/// bits (mp_interval.hpp), and from those in double words (double_word.hpp).
///
/// Exactness: every entry's bound is rigorous (double_word.hpp states the
/// double-word inputs'; the MPFR intervals round outwards).

#include "exact/dw_ball.hpp"
#include "exact/frame.hpp"
#include "exact/mp_interval.hpp"

namespace concur::detail {

class planar_data;

/// The MPFR intervals' precision (bits): docs/math.md 3 says why.
constexpr long ladder_precision = 320;
/// The signs of a grasp go through the ladder when its exact frame's
/// integers (apexes, s, w sqrt D) have more bits than this; below, the exact
/// stage is cheaper than the ladder's frames (docs/performance.md).
constexpr long ladder_bits = 256;

/// The frame of `data` in MPFR intervals of ladder_precision bits, enclosing
/// its exact frame scaled as its interval frame.  Needs the integer data.
void make_mp_frame(const planar_data& data, frame<mp_interval>& out);

/// The frame `from` (enclosures) in double words, each entry an input of the
/// bound of double_word.hpp.  False when an entry is out of the stage's range
/// (the stage is then skipped).
bool make_double_word_frame(const frame<mp_interval>& from, frame<double_word>& out);
/// The same inputs from the frame of double-word balls (dw_frame.hpp: the
/// printed approximations' frame, the same numbers), which the grasp builds
/// anyway and costs a fraction of the MPFR frame: a ball's centre hi + lo
/// with m = max(|hi| (1 + 2^-52), 2^97 r, 2^-60) rounded up.  False when an
/// entry is out of the stage's range (the caller then converts the MPFR
/// frame).
bool make_double_word_frame(const frame<dw_ball>& from, frame<double_word>& out);

/// The sign an MPFR interval proves: +1 or -1 when it excludes zero, 0 when
/// it is exactly {0}, else none.
inline uncertain_sign mp_interval_sign(const mp_interval& x) {
  const int lo = mpfr_sgn(x.lo()), hi = mpfr_sgn(x.hi());
  if (mpfr_nan_p(x.lo()) || mpfr_nan_p(x.hi())) return uncertain_sign::indeterminate();
  if (lo > 0) return uncertain_sign(1);
  if (hi < 0) return uncertain_sign(-1);
  if (lo == 0 && hi == 0) return uncertain_sign(0);
  return uncertain_sign::indeterminate();
}

}  // namespace concur::detail
