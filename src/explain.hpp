#pragma once
/// @file explain.hpp
/// The cross-check's sentence: why the criterion and the polygon agree or
/// differ, naming sectors, permutations and vertices.

#include "concur/criterion.hpp"
#include "concur/polygon.hpp"
#include "halfplane.hpp"

namespace concur::detail {

/// The cross-check of the criterion against T (empty when a sector is missing).
cross_check_result explain(const criterion_result& crit, const region& t, const prepared& pr);

}  // namespace concur::detail
