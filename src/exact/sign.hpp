#pragma once
/// @file sign.hpp
/// Signs with their certainty: what one stage of a filter proves
/// (uncertain_sign, as CGAL's Uncertain<Sign>), and what the whole cascade
/// returns (certified_sign: the exact sign and how close it came to a tie).

#include <cassert>

#include "concur/tie_level.hpp"

namespace concur::detail {

/// The sign one stage proves: -1, 0 or +1, or none (indeterminate).
class uncertain_sign {
 public:
  /// A stage that proves nothing.
  static constexpr uncertain_sign indeterminate() { return uncertain_sign(); }
  /// A proved sign s in {-1, 0, +1}.
  constexpr explicit uncertain_sign(int s) : v_(static_cast<signed char>(s)) { assert(s >= -1 && s <= 1); }

  constexpr bool is_certain() const { return v_ != unknown; }
  /// Proved strictly positive or strictly negative.
  constexpr bool is_certain_nonzero() const { return v_ == 1 || v_ == -1; }
  /// The proved sign; requires is_certain().
  constexpr int value() const {
    assert(is_certain());
    return v_;
  }

 private:
  constexpr uncertain_sign() = default;
  static constexpr signed char unknown = 2;
  signed char v_ = unknown;
};

/// The exact sign of a predicate, and the tie level of its computation:
/// none when a double stage (the filter, the double interval) proved a
/// non-zero sign, exact when the value is exactly zero, near when only a
/// later stage (double word, MPFR interval, exact) proved a non-zero sign.
struct certified_sign {
  int value;
  tie_level tie;
  /// How a stage's proved sign is certified (exactly zero is an exact tie).
  static constexpr certified_sign proved(int s, bool by_fallback) {
    return {s, s == 0 ? tie_level::exact : by_fallback ? tie_level::near : tie_level::none};
  }
};

/// How many signs each stage of the cascade settled (sign_oracle).
struct sign_stage_counts {
  int filter = 0, interval = 0, double_word = 0, mp_interval = 0, exact = 0;
};

/// Accumulates the tie level of the signs a computation rests on.
class tie_record {
 public:
  /// The sign's value, its tie level recorded.
  int operator()(const certified_sign& s) {
    level_ = worst(level_, s.tie);
    return s.value;
  }
  tie_level level() const { return level_; }

 private:
  tie_level level_ = tie_level::none;
};

}  // namespace concur::detail
