#pragma once
/// @file frame.hpp
/// Planar vectors over any number type, and the frame every predicate reads:
/// the three sector apexes and boundary directions over one number type
/// (filter, interval, double word, double-word ball, MPFR interval, plain
/// exact integers or Q(sqrt D1, sqrt D2, sqrt D3)).

#include <array>
#include <memory>
#include <type_traits>

#include "exact/double_word.hpp"
#include "exact/dw_ball.hpp"
#include "exact/field.hpp"
#include "exact/mp_interval.hpp"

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

// The balls' vector operations likewise: inlined into the balls' hot
// functions, they are compiled with those functions' instruction set
// (CONCUR_DW_HOT, dw_ball.hpp).
[[gnu::always_inline]] inline vec2<dw_ball> operator-(const vec2<dw_ball>& a, const vec2<dw_ball>& b) {
  return {a.x - b.x, a.y - b.y};
}
[[gnu::always_inline]] inline vec2<dw_ball> operator+(const vec2<dw_ball>& a, const vec2<dw_ball>& b) {
  return {a.x + b.x, a.y + b.y};
}
[[gnu::always_inline]] inline vec2<dw_ball> operator-(const vec2<dw_ball>& a) { return {-a.x, -a.y}; }
[[gnu::always_inline]] inline dw_ball cross(const vec2<dw_ball>& a, const vec2<dw_ball>& b) {
  return a.x * b.y - a.y * b.x;
}

/// The constant 0 in the number type of x (exactly 0, so the filter knows it).
inline interval zero_like(const interval&) { return interval(0); }
inline filtered zero_like(const filtered&) { return {}; }
inline double_word zero_like(const double_word&) { return {}; }
inline mp_interval zero_like(const mp_interval& x) { return mp_interval::of(mpz_class(0), x.precision()); }
inline element zero_like(const element& x) { return element(x.r, exact_int(0)); }
inline exact_int zero_like(const exact_int&) { return exact_int(0); }
/// The constant 1 in the number type of x (intervals or exact elements).
inline interval one_like(const interval&) { return interval(1); }
inline filtered one_like(const filtered&) { return {1, 1, 0}; }
inline double_word one_like(const double_word&) { return {1, 0, 1, 0, 0}; }
inline mp_interval one_like(const mp_interval& x) { return mp_interval::of(mpz_class(1), x.precision()); }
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

/// Something computed from one grasp's frame, once per number type: the
/// fallbacks of many signs need the same subexpression (rows, a point) of
/// the same frame, and each number type has one frame per grasp.  Not
/// thread-safe (one judgment, one thread).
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
    else if constexpr (std::is_same_v<F, double_word>) return double_word_;
    else if constexpr (std::is_same_v<F, dw_ball>) return dw_ball_;
    else if constexpr (std::is_same_v<F, mp_interval>) return mp_interval_;
    else if constexpr (std::is_same_v<F, exact_int>) return rational_;
    else return exact_;
  }
  std::unique_ptr<V<filtered>> filtered_;
  std::unique_ptr<V<interval>> interval_;
  std::unique_ptr<V<double_word>> double_word_;
  std::unique_ptr<V<dw_ball>> dw_ball_;
  std::unique_ptr<V<mp_interval>> mp_interval_;
  std::unique_ptr<V<exact_int>> rational_;
  std::unique_ptr<V<element>> exact_;
};

}  // namespace concur::detail
