#pragma once
// What CGAL CORE's reports become (src/cgal_core_quiet.hpp): no file, no exit.

#include <cstdint>
#include <stdexcept>

namespace concur::detail {

/// CORE reported something other than its double filter's zero-divisor
/// warning; thrown before the exit or abort CORE would have called.
struct cgal_core_failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The "possible zero divisor!" warnings of CORE's double filter in this
/// thread (harmless, see src/cgal_core_quiet.hpp; counted for the tests).
inline std::uint64_t& cgal_core_filter_warning_count() {
  thread_local std::uint64_t n = 0;
  return n;
}

}  // namespace concur::detail
