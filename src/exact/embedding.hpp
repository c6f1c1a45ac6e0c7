#pragma once
/// @file embedding.hpp
/// The approximate map from the exact planar frame back to the object frame
/// (for vertices, areas and pictures).  Exactness: approximation throughout;
/// no decision reads it.

#include <array>

namespace concur::detail {

class plane_embedding {
 public:
  /// Maps approximate 2D coordinates (x, y) * 2^e of the exact frame back to
  /// the object frame.  Not thread-safe (caches its last power of two).
  std::array<double, 3> approx_3d(double x, double y, int e) const;
  /// Converts an area a * 2^e of the exact frame to the object frame.
  double approx_area(double a, int e) const;
  /// An enclosure [lo, hi] * 2^exponent of the factor X that divides an
  /// exact-frame area to give the object frame's (X = L^2 |u|^2 2^iso |K|
  /// of the integer setup, docs/math.md 6).
  struct interval_power {
    double lo = 0, hi = 0;
    long exponent = 0;
  };
  const interval_power& area_divisor() const { return area_divisor_; }
  /// Enclosures of the same map for certified vertices: a point (x, y) 2^e
  /// of the interval frame is origin + x 2^e u + y 2^e v, each coordinate
  /// of u and v enclosed as [lo, hi] 2^exponent, the origin's as [lo, hi]
  /// (unbounded when it is beyond binary64).
  const std::array<interval_power, 3>& u_enclosure() const { return u_enclosure_; }
  const std::array<interval_power, 3>& v_enclosure() const { return v_enclosure_; }
  const std::array<std::array<double, 2>, 3>& origin_enclosure() const { return origin_enclosure_; }
  /// The frame stretches its second axis against the first by a factor
  /// 2^iso / |K| in [2^-1/2, 2^1/2]: (x * stretch(), y) is a similarity image of
  /// the contact plane (for pictures).
  double stretch() const { return stretch_; }
  /// Unit vectors of the object frame along the frame's two axes, u / |u| and
  /// (K x u) / |K x u|.
  std::array<std::array<double, 3>, 2> approx_axes() const;

 private:
  friend class planar_data;  // its setups fill the map
  // Back-map p = r1 + (x u / |u|^2 + y v / |v|^2) / L, approximated.
  std::array<long double, 3> origin_, u_, v_;  // long double: a wider exponent range
  long double area_factor_ = 0;
  interval_power area_divisor_;
  std::array<interval_power, 3> u_enclosure_{}, v_enclosure_{};
  std::array<std::array<double, 2>, 3> origin_enclosure_{};
  double stretch_ = 1;
  mutable int scale_exponent_ = 0;  ///< approx_3d's last exponent and its power of two
  mutable long double scale_ = 1;
};

}  // namespace concur::detail
