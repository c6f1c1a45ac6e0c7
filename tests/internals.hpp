#pragma once
// The tests' one door into concur's private headers (src/): the exact layer,
// the prepared grasp, the judgment's steps, the half-plane layer, the CGAL
// seam and the CGAL reference computations.  Tests that check internals
// include this, never a private header by name.

#include "cgal_core_report.hpp"
#include "cgal_reference.hpp"
#include "exact/field.hpp"
#include "exact/oracle.hpp"
#include "exact/predicates.hpp"
#include "halfplane.hpp"
#include "internal.hpp"
#include "judgment.hpp"
#include "polygon_cgal.hpp"
#include "prepared.hpp"

#include <optional>

namespace concur::test {

/// What a filter stage proved, as an optional (nullopt: nothing).
inline std::optional<int> proved(detail::uncertain_sign s) {
  return s.is_certain() ? std::optional<int>(s.value()) : std::nullopt;
}

}  // namespace concur::test
