#pragma once
// Internal entry points working on a prepared grasp, so that judge() prepares once.

#include "concur/criterion.hpp"
#include "concur/forces.hpp"
#include "concur/sector.hpp"
#include "exact/prepared.hpp"

namespace concur::detail {

std::array<sector_info, 3> sectors_of(const prepared& p);
criterion_result criterion_of(const prepared& p);
force_closure_result force_closure_of(const prepared& p, const grasp& g);

/// Location of apex r_p against the closed sector S_k (p != k).
location locate_apex(const prepared& pr, int p, int k);

}  // namespace concur::detail
