#pragma once
// The tests' one door into concur's private headers (src/): the exact layer,
// the prepared grasp, the judgment's steps, the half-plane layer, the CGAL
// seam, the CGAL reference computations and the strict JSON scanner.  Tests
// that check internals include this, never a private header by name --
// except test_cgal_core.cpp, which must include cgal_core_quiet.hpp before
// CGAL's CORE headers, as src/polygon_cgal.cpp does.  (The fuzz harnesses,
// built with clang and without CGAL's compile definitions, include the one
// private header they need, json_line.hpp, which depends on nlohmann/json
// only.)

#include "canonical_witness.hpp"
#include "cgal_core_report.hpp"
#include "cgal_reference.hpp"
#include "exact/dw_atan.hpp"
#include "exact/field.hpp"
#include "exact/oracle.hpp"
#include "exact/pyramid.hpp"
#include "exact/predicates.hpp"
#include "halfplane.hpp"
#include "internal.hpp"
#include "json_line.hpp"
#include "judgment.hpp"
#include "polygon_cgal.hpp"
#include "prepared.hpp"
#include "printed_forces.hpp"

#include <optional>

namespace concur::test {

/// What a filter stage proved, as an optional (nullopt: nothing).
inline std::optional<int> proved(detail::uncertain_sign s) {
  return s.is_certain() ? std::optional<int>(s.value()) : std::nullopt;
}

}  // namespace concur::test
