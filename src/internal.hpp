#pragma once
// The judgment's steps on a prepared grasp, so that judge() prepares once.

#include "concur/criterion.hpp"
#include "concur/forces.hpp"
#include "concur/polygon.hpp"
#include "concur/sector.hpp"
#include "prepared.hpp"

namespace concur::detail {

std::array<sector_info, 3> sectors_of(const prepared& p);
criterion_result criterion_of(const prepared& p);
/// `cone_is_zero`, when given, is set when the closed cone {a : G a >= 0} is
/// {0} (no candidate extreme ray: not force closure).
force_closure_result force_closure_of(const prepared& p, bool* cone_is_zero = nullptr);

}  // namespace concur::detail
