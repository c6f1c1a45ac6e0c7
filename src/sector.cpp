// The frictional sectors' report: existence exactly, angles approximated.
#include "concur/sector.hpp"

#include <cmath>

#include "exact/rounding.hpp"
#include "internal.hpp"

namespace concur {
namespace detail {

std::array<sector_info, 3> sectors_of(const prepared& p) {
  constexpr double deg = 180.0 / 3.14159265358979323846;
  std::array<sector_info, 3> out;
  for (int i = 0; i < 3; ++i) {
    const sector_exact& se = p.data().sector_with_angles(i);
    sector_info& s = out[static_cast<std::size_t>(i)];
    s.exists = se.exists;
    s.tangent = se.tangent;
    s.tie = se.tie;
    // Approximations only: the decisions above were made exactly.
    s.delta_deg = std::isinf(se.tan2_delta) ? 90.0 : std::atan(std::sqrt(se.tan2_delta)) * deg;
    if (se.exists) s.half_angle_deg = std::atan(std::sqrt(se.tan2_half_angle)) * deg;
    if (se.pyramid_edges > 0) {
      s.pyramid_edges = se.pyramid_edges;
      if (se.cone_tan2_half_angle >= 0) s.cone_half_angle_deg = std::atan(std::sqrt(se.cone_tan2_half_angle)) * deg;
      if (se.exists) {
        std::array<vector_3, 2> b;
        for (int sd = 0; sd < 2; ++sd)
          for (int d = 0; d < 3; ++d) b[sd][d] = rational(se.boundary3[sd][d]);
        s.boundary = b;
      }
    }
  }
  return out;
}

}  // namespace detail

std::array<sector_info, 3> frictional_sectors(const grasp& g) {
  const detail::nearest_everywhere nearest;  // as judge(): the same doubles in every mode
  return detail::sectors_of(detail::prepared(g));
}

}  // namespace concur
