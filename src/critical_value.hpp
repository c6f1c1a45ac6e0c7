#pragma once
/// @file critical_value.hpp
/// Internal: an isolated root of an event polynomial described as the public
/// critical_value (critical_value.cpp), for the search of critical_friction.cpp.

#include "concur/critical_friction.hpp"
#include "exact/roots.hpp"

namespace concur::detail {

/// x rounded to the nearest double, or +inf beyond binary64.
double nearest_or_inf(const mpq_class& x);

/// The public description of an isolated root of u = mu^2: its rational
/// value when it has one, its bounds and its double (events added by the
/// caller).
critical_value describe(real_root root);

/// The value "never" (mu* = infinity).
critical_value infinite_value();

}  // namespace concur::detail
