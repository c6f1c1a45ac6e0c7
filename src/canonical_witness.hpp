#pragma once
/// @file canonical_witness.hpp
/// Internal: the printed force-closure witness that does not depend on the
/// input's scale or on how the frame was set up (canonical_witness.cpp),
/// for force_closure_of (forces.cpp).

#include <array>
#include <vector>

#include "prepared.hpp"

namespace concur::detail {

/// A kept extreme ray of the admissible internal-force cone: sign * (g_m x g_n)
/// for rows m, n of G.
struct ray_of_cone {
  int m, n, sign;
};

/// The sum of the kept extreme rays of G's rows normalised to unit length and
/// rounded to the grid 2^-bits Z (bits <= 52): the same doubles at any input
/// scale and in every setup (docs/cli.md).  An approximation; the caller
/// checks it exactly.
std::array<double, 3> canonical_witness(const prepared& pr, const std::vector<ray_of_cone>& kept, int bits);

}  // namespace concur::detail
