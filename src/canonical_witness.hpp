#pragma once
/// @file canonical_witness.hpp
/// Internal: the printed force-closure witness that does not depend on the
/// input's scale or on how the frame was set up (canonical_witness.cpp),
/// for force_closure_of (forces.cpp).

#include <array>
#include <optional>
#include <vector>

#include "prepared.hpp"

namespace concur::detail {

/// A kept extreme ray of the admissible internal-force cone: sign * (g_m x g_n)
/// for rows m, n of G.
struct ray_of_cone {
  int m, n, sign;
};

/// The point of the grid 2^-bits Z (bits <= 52) nearest every real of the
/// ball b (floor(x 2^bits + 1/2)), when they share one (rounding to
/// nearest).
std::optional<double> grid_point(const dw_ball& b, int bits);

/// Unit rows on the grid, each when its enclosures fix every coordinate's
/// grid point; rows marked in `skip` are left empty.
using unit_rows = std::array<std::optional<std::array<double, 3>>, 6>;
/// From a frame of double-word balls (the rows, their lengths and the
/// quotients in balls).
unit_rows unit_rows_by_balls(const frame<dw_ball>& f, int bits, const std::array<bool, 6>& skip);
/// From MPFR enclosures of the rows: enclosed in doubles and normalised in
/// intervals, else normalised in MPFR.
unit_rows unit_rows_by_mpfr(const six_rows<mp_interval>& rows, int bits, const std::array<bool, 6>& skip);

/// The sum of the kept extreme rays of G's rows normalised to unit length and
/// rounded to the grid 2^-bits Z (bits <= 52): the same doubles at any input
/// scale and in every setup (docs/cli.md).  An approximation; the caller
/// checks it exactly.
std::array<double, 3> canonical_witness(const prepared& pr, const std::vector<ray_of_cone>& kept, int bits);

}  // namespace concur::detail
