#pragma once
/// @file cgal_reference.hpp
/// Independent recomputations with CGAL, for tests and benchmarks only (not
/// used by any judgment): defined in src/polygon_cgal.cpp, the one CGAL
/// translation unit, so that neither tests nor benchmarks compile CGAL again.

#include <array>

#include "prepared.hpp"

namespace concur::detail {

/// The criterion's per-permutation (inside, boundary, outside) counts
/// recomputed independently with CGAL rays and predicates.
std::array<std::array<int, 3>, 3> cgal_criterion_counts(const prepared& pr);

}  // namespace concur::detail
