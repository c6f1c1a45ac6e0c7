#pragma once
/// @file prepared.hpp
/// A grasp reduced to exact planar data, with filtered signs of predicates.
///
/// The contact plane is mapped to 2D by M(x) = (x . u, x . v) with
/// u = r2 - r1 and v = K x u.  M is linear with determinant |u|^2 |K|^2 > 0
/// on the plane, so it keeps lines, rays, incidences and the orientation
/// cross(a, b) = (a x b) . K up to a positive factor.  Positions are
/// M(r_i - r1) and all share one positive scale; each contact's boundary
/// directions are d_i(+/-) = S_i +/- sqrt(D_i) W_i with integer S_i, W_i, D_i
/// (the spec's s_i, w_i, D_i after clearing denominators, which multiplies
/// each direction by a positive rational and so changes no sign).
///
/// Exactness: every sign is exact; a double interval decides it when it can,
/// else the exact layer (field.hpp) does.

#include "concur/grasp.hpp"
#include "exact/field.hpp"

#include <array>
#include <memory>

namespace concur::detail {

template <class F>
struct vec2 {
  F x, y;
};
template <class F>
vec2<F> operator-(const vec2<F>& a, const vec2<F>& b) {
  return {a.x - b.x, a.y - b.y};
}
template <class F>
vec2<F> operator+(const vec2<F>& a, const vec2<F>& b) {
  return {a.x + b.x, a.y + b.y};
}
template <class F>
vec2<F> operator-(const vec2<F>& a) {
  return {-a.x, -a.y};
}
template <class F>
F cross(const vec2<F>& a, const vec2<F>& b) {
  return a.x * b.y - a.y * b.x;
}
template <class F>
F dot(const vec2<F>& a, const vec2<F>& b) {
  return a.x * b.x + a.y * b.y;
}

/// Side of a sector boundary: minus is d_i-, plus is d_i+ (cross(d-, d+) > 0).
enum side : int { minus = 0, plus = 1 };

/// Apexes and boundary directions of the three sectors over a number type F.
template <class F>
struct frame {
  std::array<vec2<F>, 3> apex;
  std::array<std::array<vec2<F>, 2>, 3> dir;  ///< dir[i][side]
};

/// Exact, integer planar data of one sector (meaningful when it exists).
struct sector_exact {
  bool exists = false;
  bool tangent = false;
  std::array<mpz_class, 2> s, w;  ///< 2D images of s_i, w_i, scaled
  mpz_class d;                    ///< radicand (0 when the sector does not exist)
  double tan2_delta = 0;          ///< approximation; +inf when the normal is along K
  double tan2_half_angle = 0;     ///< approximation; meaningful when exists
};

class prepared {
 public:
  explicit prepared(const grasp& g);
  prepared(const prepared&) = delete;
  prepared& operator=(const prepared&) = delete;

  const sector_exact& sector(int i) const { return sectors_[static_cast<std::size_t>(i)]; }
  bool all_sectors_exist() const {
    return sectors_[0].exists && sectors_[1].exists && sectors_[2].exists;
  }
  /// Integer 2D apex of contact i (common positive scale).
  const std::array<mpz_class, 2>& apex(int i) const { return apex_[static_cast<std::size_t>(i)]; }

  /// Exact sign of expr(frame<F>) where expr is a generic callable; requires
  /// all sectors to exist.  Tries the interval frame, then the exact one.
  template <class Expr>
  int sign(Expr&& expr) const {
    {
      CGAL::Protect_FPU_rounding<true> guard;
      const int s = interval_sign(expr(interval_frame_));
      if (s != 2) {
        ++stats().filtered;
        return s;
      }
    }
    ++fallbacks_;
    return detail::sign(expr(exact_frame()));
  }

  const frame<element>& exact_frame() const;
  /// The interval frame is the exact one scaled by powers of two: apexes by
  /// 2^-apex_exponent(), contact i's directions by 2^-direction_exponent(i).
  const frame<interval>& interval_frame() const { return interval_frame_; }
  long apex_exponent() const { return apex_exponent_; }
  long direction_exponent(int i) const { return direction_exponent_[static_cast<std::size_t>(i)]; }
  /// How many signs this grasp has needed the exact fallback for.
  int fallbacks() const { return fallbacks_; }

  /// Maps 2D frame coordinates (x, y), in the apex scale, back to the 3D point.
  /// Exactness: exact.
  vector_3 to_3d(const rational& x, const rational& y) const;
  /// The same for approximate frame coordinates.  Exactness: approximation.
  std::array<double, 3> approx_3d(double x, double y) const;
  /// Converts an area in frame units to the object frame.  Exactness: approximation.
  double approx_area(double area_frame) const { return area_frame * area_factor_; }

 private:
  std::array<sector_exact, 3> sectors_;
  std::array<std::array<mpz_class, 2>, 3> apex_;
  frame<interval> interval_frame_;
  long apex_exponent_ = 0;
  std::array<long, 3> direction_exponent_{};
  struct exact_state {
    radicands rad;
    frame<element> fr;
    explicit exact_state(const std::array<mpz_class, 3>& d) : rad(d) {}
  };
  mutable std::unique_ptr<exact_state> exact_;
  mutable int fallbacks_ = 0;
  // 3D back-map: p = r1 + (x*scale) * ... see to_3d.
  vector_3 origin_, u_, v_;
  rational uu_, vv_, apex_scale_;
  std::array<double, 3> origin_d_, u_d_, v_d_;  // u / (scale |u|^2), v / (scale |v|^2)
  double area_factor_ = 0;
};

}  // namespace concur::detail
