#pragma once
/// @file dw_frame.hpp
/// A grasp's exact frame, scaled as its interval frame (planar_data), in
/// double-word balls (dw_ball.hpp), with the exact map from frame points
/// back to the object frame: the printed approximations' second stage
/// (area.cpp; docs/math.md section 8b).  Straight from the doubles when the
/// inputs are doubles (the lazy setup's formulas, no GMP), else from the
/// integer data.
///
/// Exactness: every ball encloses the exact number it stands for; `ok` is
/// false when a number fell out of the balls' range (the stage is skipped).

#include <gmpxx.h>

#include <array>

#include "exact/dw_ball.hpp"
#include "exact/frame.hpp"

namespace concur::detail {

class planar_data;
struct planar_input;

struct dw_setup {
  bool ok = false;        ///< every number below in range (implies frame_ok)
  bool frame_ok = false;  ///< f's numbers in range: the map's may not be (positions near 10^200)
  /// origin, u and v in range (implies frame_ok); area_scale may not be
  /// (an area beyond the doubles, positions near 10^200).
  bool map_ok = false;
  frame<dw_ball> f;  ///< the interval frame's numbers (the exact frame times powers of two)
  /// The object point of the frame point (x, y) of f: origin + x u + y v.
  std::array<dw_ball, 3> origin, u, v;
  /// A polygon's area in the object frame is its area in f times this.
  dw_ball area_scale;
};

/// z as a ball at its own scale (tmp: scratch): its top 53 bits, then the
/// top 53 bits of the rest, within 2^-104 of z relatively.
/// Read from z's limbs; equal to ball_of_by_gmp's.
scaled_ball ball_of(const mpz_class& z, mpz_class& tmp);
/// The same ball by GMP's integer calls (shifts, a subtraction,
/// mpz_get_d_2exp): ball_of's fallback, and its reference in the tests.
scaled_ball ball_of_by_gmp(const mpz_class& z, mpz_class& tmp);

/// The frame and map of `data` (whose inputs are `in`).  Rounding: sets
/// its own (to nearest).
dw_setup make_dw_setup(const planar_data& data, const planar_input& in);

}  // namespace concur::detail
