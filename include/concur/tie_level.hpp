#pragma once
/// @file tie_level.hpp
/// How close a computation came to a tie.

namespace concur {

/// How close the signs a verdict rests on came to a tie.  Ordered: a
/// computation's level is the highest of its signs' levels.
enum class tie_level : unsigned char {
  none = 0,   ///< every sign was settled by a double filter or interval
  near = 1,   ///< some sign needed the exact fallback (no double interval could settle it)
  exact = 2,  ///< some sign was exactly zero: a boundary case
};

/// The higher of two levels.
constexpr tie_level worst(tie_level a, tie_level b) { return a < b ? b : a; }
/// The level as the number 0, 1 or 2.
constexpr int to_int(tie_level t) { return static_cast<int>(t); }

}  // namespace concur
