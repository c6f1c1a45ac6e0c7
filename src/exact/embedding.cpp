// The approximate map from the exact planar frame back to the object frame.
#include "exact/embedding.hpp"

#include <algorithm>
#include <cmath>

namespace concur::detail {

std::array<double, 3> plane_embedding::approx_3d(double x, double y, int e) const {
  if (e != scale_exponent_) {  // the same e for all of a polygon's vertices: ldexp once
    scale_ = std::ldexp(1.0L, e);  // long double: no overflow for |e| < 16000
    scale_exponent_ = e;
  }
  const long double scale = scale_;
  const long double lx = static_cast<long double>(x) * scale, ly = static_cast<long double>(y) * scale;
  std::array<double, 3> p;
  for (int d = 0; d < 3; ++d) p[d] = static_cast<double>(origin_[d] + lx * u_[d] + ly * v_[d]);
  return p;
}

double plane_embedding::approx_area(double a, int e) const {
  return static_cast<double>(std::ldexp(static_cast<long double>(a), e) * area_factor_);
}

std::array<std::array<double, 3>, 2> plane_embedding::approx_axes() const {
  std::array<std::array<double, 3>, 2> out{};
  const std::array<const std::array<long double, 3>*, 2> src = {&u_, &v_};  // positive multiples of u, K x u
  for (int a = 0; a < 2; ++a) {
    const auto& x = *src[static_cast<std::size_t>(a)];
    const long double m = std::max({std::fabs(x[0]), std::fabs(x[1]), std::fabs(x[2])});
    long double n2 = 0;
    for (int d = 0; d < 3; ++d) n2 += (x[d] / m) * (x[d] / m);
    for (int d = 0; d < 3; ++d) out[static_cast<std::size_t>(a)][d] = static_cast<double>(x[d] / m / std::sqrt(n2));
  }
  return out;
}

}  // namespace concur::detail
