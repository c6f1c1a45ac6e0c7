#pragma once
// The concurrent polygon's area from its exact vertices, certified
// (docs/cli.md "area", docs/math.md 6).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "halfplane.hpp"
#include "prepared.hpp"

namespace concur::detail {

struct certified_area {
  double value = 0;     ///< within 2^-49 relatively, or correctly rounded (see polygon_result::area)
  std::string decimal;  ///< 17 significant digits, when beyond binary64's normal range
  bool certified = false;  ///< false only when 16,384-bit intervals could not settle it
};

/// The area of the bounded 2-dimensional region `r` (object frame).
/// `order` lists r's vertex indices counter-clockwise as the approximations
/// put them; when exact signs show that order wrong (vertices closer than
/// their approximations' error), it is replaced by the true one.
/// Stage 1: double intervals on the interval frame; stage 2: MPFR intervals
/// on the exact frame at 128, 256, ..., 16384 bits.
certified_area area_of(const prepared& pr, const region& r, std::vector<std::size_t>& order);

/// The vertex v in the object frame, from its exact value: each coordinate
/// within 2^-46 max(|v|, |r_1|) (max norms; double intervals), or, when
/// those cannot show that, within 2^-80 of that relatively before the one
/// rounding to double (MPFR intervals at 128 to 16,384 bits).  Falls back to
/// the plain approximation only if 16,384 bits do not suffice (never seen).
std::array<double, 3> vertex_of(const prepared& pr, const vertex& v);

}  // namespace concur::detail
