#pragma once
/// @file prepared.hpp
/// A grasp reduced to exact planar data, with filtered signs of predicates.
///
/// Positions are first scaled by the lcm L of their denominators (R_i = L r_i)
/// and each normal by the lcm of its own, so all data are integers.  The
/// contact plane is mapped to 2D by M(x) = (2^e x . u, x . v) with u = R2 - R1,
/// v = K x u and 2^e ~ |K| (so both axes have one scale: |v| = |K| |u|).  M is
/// linear with determinant 2^e |u|^2 |K|^2 > 0 on the plane, so
/// it keeps lines, rays, incidences and the orientation cross(a, b) =
/// (a x b) . K up to a positive factor.  Apexes are M(R_i - R1); each
/// contact's boundary directions are d_i(+/-) = S_i +/- sqrt(D_i) W_i with
///   S_i = q N k M(n),  W_i = M(K x n),  D_i = (p^2 (N k - c^2) - q^2 c^2) N,
/// (mu = p/q, c = n . K, N = |n|^2, k = |K|^2), the spec's s_i +/- sqrt(D) w_i
/// times the positive q N / k: M(s) = k M(n) because M(K) = 0, and
/// M(w) = k M(K x n).  No sign changes.
///
/// Exactness: every sign is exact; a double interval decides it when it can,
/// else the exact layer (field.hpp) does.

#include "concur/grasp.hpp"
#include "exact/field.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>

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

// The filter's vector operations, inlined always: they are most of the work
// of a judgment and cheap enough that a call would double them.
[[gnu::always_inline]] inline vec2<filtered> operator-(const vec2<filtered>& a, const vec2<filtered>& b) {
  return {a.x - b.x, a.y - b.y};
}
[[gnu::always_inline]] inline vec2<filtered> operator+(const vec2<filtered>& a, const vec2<filtered>& b) {
  return {a.x + b.x, a.y + b.y};
}
[[gnu::always_inline]] inline vec2<filtered> operator-(const vec2<filtered>& a) { return {-a.x, -a.y}; }
[[gnu::always_inline]] inline filtered cross(const vec2<filtered>& a, const vec2<filtered>& b) {
  return a.x * b.y - a.y * b.x;
}
[[gnu::always_inline]] inline filtered dot(const vec2<filtered>& a, const vec2<filtered>& b) {
  return a.x * b.x + a.y * b.y;
}

/// The constant 0 in the number type of x (exactly 0, so the filter knows it).
inline interval zero_like(const interval&) { return interval(0); }
inline filtered zero_like(const filtered&) { return {}; }
inline element zero_like(const element& x) { return element(x.r, exact_int(0)); }
inline exact_int zero_like(const exact_int&) { return exact_int(0); }
/// The constant 1 in the number type of x (intervals or exact elements).
inline interval one_like(const interval&) { return interval(1); }
inline filtered one_like(const filtered&) { return {1, 1, 0}; }
inline element one_like(const element& x) { return element(x.r, exact_int(1)); }
inline exact_int one_like(const exact_int&) { return exact_int(1); }
inline int sign(const exact_int& x) { return CGAL::sign(x); }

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
  std::array<mpz_class, 2> s, w;  ///< 2D images of s_i, w_i, scaled (s also when tangent)
  mpz_class d;                    ///< radicand (0 when the sector does not exist)
  double tan2_delta = 0;          ///< approximation; +inf when the normal is along K
  double tan2_half_angle = 0;     ///< approximation; meaningful when exists
  /// How close existence was: 2 tangent (D = 0), 1 a double evaluation of D's
  /// numerator could not have settled its sign, else 0.
  int tie = 0;
};

/// Something computed from a prepared grasp's frame, once per number type:
/// the fallbacks of many signs need the same subexpression (rows, a point) of
/// the same frame, and each number type has one frame per grasp.
template <template <class> class V>
class per_frame {
 public:
  template <class F, class Make>
  const V<F>& get(Make&& make) {
    std::unique_ptr<V<F>>& slot = slot_for<F>();
    if (!slot) slot = std::make_unique<V<F>>(make());
    return *slot;
  }

 private:
  template <class F>
  std::unique_ptr<V<F>>& slot_for() {
    if constexpr (std::is_same_v<F, filtered>) return filtered_;
    else if constexpr (std::is_same_v<F, interval>) return interval_;
    else if constexpr (std::is_same_v<F, exact_int>) return rational_;
    else return exact_;
  }
  std::unique_ptr<V<filtered>> filtered_;
  std::unique_ptr<V<interval>> interval_;
  std::unique_ptr<V<exact_int>> rational_;
  std::unique_ptr<V<element>> exact_;
};
class prepared {
 public:
  explicit prepared(const grasp& g);
  /// As above; `from_doubles = false` forces the integer setup, `filter =
  /// false` leaves the filter out of every sign (tests).
  prepared(const grasp& g, bool from_doubles, bool filter = true);
  prepared(const prepared&) = delete;
  prepared& operator=(const prepared&) = delete;

  /// Existence, tangency, tie level and the approximate angles of sector i.
  /// Its integer data (s, w, d) are valid only through exact_sector().
  const sector_exact& sector(int i) const { return sectors_[static_cast<std::size_t>(i)]; }
  /// Sector i with its integer data.
  const sector_exact& exact_sector(int i) const {
    ensure_integers();
    return sectors_[static_cast<std::size_t>(i)];
  }
  bool all_sectors_exist() const {
    return sectors_[0].exists && sectors_[1].exists && sectors_[2].exists;
  }
  /// Integer 2D apex of contact i.
  const std::array<mpz_class, 2>& apex(int i) const {
    ensure_integers();
    return apex_[static_cast<std::size_t>(i)];
  }

  /// Exact sign of expr(frame<F>) where expr is a generic callable; requires
  /// all sectors to exist.  Tries the filter frame, the interval frame, then
  /// the exact one.
  template <class Expr>
  int sign(Expr&& expr) const {
    if (filter_ok_) {  // no rounding mode needed
      const int s = filtered_sign(expr(filter_frame_));
      if (s != 2) {
        if (s == 0) tie_ = 2;  // proved exactly zero
        return s;
      }
    }
    {
      // Setting the rounding mode costs several times an interval operation:
      // inside an upward_scope it is already set.
      std::optional<CGAL::Protect_FPU_rounding<true>> guard;
      if (upward_depth_ == 0) guard.emplace();
      else ensure_upward();
      const int s = interval_sign(expr(interval_frame_));
      if (s != 2) {
        if (s == 0) tie_ = 2;  // a point interval [0, 0]: exactly zero
        return s;
      }
    }
    ++fallbacks_;
    // All directions rational (every radicand a perfect square): plain
    // integers, no field elements.
    const int s = rational_directions() ? detail::sign(expr(rational_frame())) : detail::sign(expr(exact_frame()));
    tie_ = std::max(tie_, s == 0 ? 2 : 1);
    return s;
  }

  /// sign(expr) when `quick`, the caller's own filter evaluation of the same
  /// expression (possibly rearranged, from shared subexpressions), does not
  /// prove a non-zero sign; `quick` is only used when filter_ok().
  template <class Expr>
  int sign(const filtered& quick, Expr&& expr) const {
    if (filter_ok_) {
      const int s = filtered_sign(quick);
      if (s == 1 || s == -1) return s;
    }
    return sign(std::forward<Expr>(expr));
  }

  /// Rounding upward for a region of many signs (the interval frame's
  /// arithmetic needs it; the filter and the exact fallback do not care).
  /// Lazy: the mode is switched on the first sign that reaches the interval
  /// frame (or ensure_upward()), and restored when the outermost scope ends.
  /// Approximations that use libm or MPFR must set their own mode inside.
  class upward_scope {
   public:
    explicit upward_scope(const prepared& p) : p_(p) { ++p_.upward_depth_; }
    ~upward_scope() {
      if (--p_.upward_depth_ == 0 && p_.switched_) {
        CGAL::FPU_set_cw(p_.saved_mode_);
        p_.switched_ = false;
      }
    }
    upward_scope(const upward_scope&) = delete;
    upward_scope& operator=(const upward_scope&) = delete;

   private:
    const prepared& p_;
  };
  /// Inside an upward_scope: rounding upward from here to the scope's end
  /// (for interval arithmetic the caller does itself).
  void ensure_upward() const {
    if (upward_depth_ > 0 && !switched_) {
      saved_mode_ = CGAL::FPU_get_and_set_cw(CGAL_FE_UPWARD);
      switched_ = true;
    }
  }

  /// The closest call among the signs taken since the last take_tie():
  /// 0 all settled by the filter or the double interval, 1 some needed the exact fallback
  /// (a near tie), 2 some were exactly zero (an exact tie).
  int take_tie() const {
    const int t = tie_;
    tie_ = 0;
    return t;
  }
  /// Puts back a level taken earlier (raising the current one to it).
  void restore_tie(int level) const { tie_ = std::max(tie_, level); }

  const frame<element>& exact_frame() const;
  /// The exact frame over plain integers, when every direction is rational
  /// (rational_directions()).
  const frame<exact_int>& rational_frame() const;
  bool rational_directions() const {
    ensure_integers();
    return rational_;
  }
  /// The interval frame is the exact one scaled by powers of two: apexes by
  /// 2^-apex_exponent(), contact i's directions by 2^-direction_exponent(i).
  const frame<interval>& interval_frame() const { return interval_frame_; }
  /// The interval frame as the filter's inputs (same scale); usable only when
  /// filter_ok() (every enclosure finite).
  const frame<filtered>& filter_frame() const { return filter_frame_; }
  bool filter_ok() const { return filter_ok_; }
  long apex_exponent() const { return apex_exponent_; }
  long direction_exponent(int i) const { return direction_exponent_[static_cast<std::size_t>(i)]; }
  /// ... with S_i 2^-g, W_i 2^(h - g), D_i 2^-2h, g = direction_exponent(i),
  /// h = radicand_exponent(i).
  long radicand_exponent(int i) const {
    ensure_integers();
    return radicand_exponent_[static_cast<std::size_t>(i)];
  }
  /// Contact i's position as doubles: the inputs themselves when they are
  /// doubles, else nearest doubles of g's.  Exactness: approximation.
  std::array<double, 3> approx_position(const grasp& g, int i) const {
    if (doubles_) return doubles_->position[static_cast<std::size_t>(i)];
    return {g[i].position[0].get_d(), g[i].position[1].get_d(), g[i].position[2].get_d()};
  }
  /// Whether the setup came straight from double inputs (the integer data
  /// then follow on first use).
  bool from_doubles() const { return doubles_ != nullptr; }
  /// How many signs this grasp has needed the exact fallback for.
  int fallbacks() const { return fallbacks_; }

  /// Maps approximate 2D coordinates (x, y) * 2^e of the exact frame back to
  /// the object frame.  Exactness: approximation.
  std::array<double, 3> approx_3d(double x, double y, int e) const;
  /// Converts an area a * 2^e of the exact frame to the object frame.
  /// Exactness: approximation.
  double approx_area(double a, int e) const;
  /// The frame stretches its second axis against the first by a factor
  /// 2^iso / |K| in [2^-1/2, 2^1/2]: (x * stretch(), y) is a similarity image of
  /// the contact plane (for pictures).  Exactness: approximation.
  double stretch() const { return stretch_; }
  /// Unit vectors of the object frame along the frame's two axes, u / |u| and
  /// (K x u) / |K x u|.  Exactness: approximation.
  std::array<std::array<double, 3>, 2> approx_axes() const;

 private:
  // Two setups.  Any rational input: integer data first (integers(g, true)),
  // the interval frame enclosing them.  Inputs that are all doubles of
  // moderate exponent: the interval frame straight from the doubles
  // (set_up_from_doubles), scaled to enclose the same integer data, which
  // are computed on first use (ensure_integers) -- most grasps never need them.
  bool set_up_from_doubles(const grasp& g);
  void integers(const grasp& g, bool full) const;
  void ensure_integers() const {
    if (doubles_ && !integers_ready_) build_integers();
  }
  void build_integers() const;
  struct double_inputs {
    std::array<std::array<double, 3>, 3> position, normal;
    std::array<double, 3> mu;
  };
  std::unique_ptr<double_inputs> doubles_;
  mutable bool integers_ready_ = false;
  long iso_ = 0;  ///< the frame's first axis is scaled by 2^iso_ (integer data)
  // Lazily completed caches (integer data) are mutable.
  mutable std::array<sector_exact, 3> sectors_;
  mutable std::array<std::array<mpz_class, 2>, 3> apex_;
  frame<interval> interval_frame_;
  void set_up_filter();
  frame<filtered> filter_frame_;
  bool filter_ok_ = false;
  long apex_exponent_ = 0;
  std::array<long, 3> direction_exponent_{};
  mutable std::array<long, 3> radicand_exponent_{};
  struct exact_state {
    radicands rad;
    frame<element> fr;
    explicit exact_state(const std::array<mpz_class, 3>& d) : rad(d) {}
  };
  mutable std::unique_ptr<exact_state> exact_;
  mutable std::unique_ptr<frame<exact_int>> rational_frame_;
  mutable bool rational_ = false;
  mutable int fallbacks_ = 0;
  mutable int upward_depth_ = 0;
  mutable bool switched_ = false;  ///< an upward_scope has set the mode
  mutable CGAL::FPU_CW_t saved_mode_{};
  mutable int tie_ = 0;
  // Back-map p = r1 + (x u / |u|^2 + y v / |v|^2) / L, approximated.
  std::array<long double, 3> origin_d_, u_d_, v_d_;  // long double: a wider exponent range
  long double area_factor_ = 0;
  mutable int scale_exponent_ = 0;  ///< approx_3d's last exponent and its power of two
  mutable long double scale_ = 1;
  double stretch_ = 1;
};

}  // namespace concur::detail
