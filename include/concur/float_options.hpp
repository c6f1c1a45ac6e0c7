#pragma once
/// @file float_options.hpp
/// The float reference's settings (float_reference.hpp), apart so that
/// io.hpp's judge_options can hold them without the float reference itself.

namespace concur::float_reference {

/// Which half-angle formula to use.
enum class half_angle_formula {
  corrected,  ///< cos psi = cos alpha / cos delta (docs/math.md)
  paper,      ///< the paper's printed Eq. (4): psi = asin(sqrt(1 - tan^2 delta / tan^2 alpha))
};

struct options {
  double epsilon = 1e-9;  ///< the paper's "small numerical tolerance"
  half_angle_formula formula = half_angle_formula::corrected;
};

}  // namespace concur::float_reference
