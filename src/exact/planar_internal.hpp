#pragma once
/// @file planar_internal.hpp
/// What the two setups of planar_data share (planar.cpp: the integer setup;
/// planar_lazy.cpp: the setup straight from double inputs).  Private to
/// those two files.

#include <algorithm>
#include <cmath>

#include "exact/field.hpp"

namespace concur::detail::planar_internal {

// Sector existence is a near tie when its radicand's numerator num = a2 - b2
// (a2 = p^2 (N k - c^2), b2 = q^2 c^2) has 50 binary digits fewer than the
// larger term: bits(num) + 50 < max(bits(a2), bits(b2)), bits(x) the binary
// exponent floor(log2 |x|) + 1 (0 for 0).  A double evaluation of each term
// carries ~2^-52 relative error, so closer than that float code cannot know
// num's sign.  The test is unchanged by a common power-of-two scale of the
// three, so the double setup (whose num, a2, b2 are the integers times one
// power of two) decides the same test from its enclosures' exponents.
inline bool sector_near_tie(long bits_num, long bits_a2, long bits_b2) { return bits_num + 50 < std::max(bits_a2, bits_b2); }

/// The larger magnitude of an interval's ends.
inline double magnitude(const interval& x) { return std::max(std::fabs(x.inf()), std::fabs(x.sup())); }

}  // namespace concur::detail::planar_internal
