#pragma once
/// @file cgal_core_quiet.hpp
/// CGAL CORE without its file and its exit: include this before any other
/// CGAL header, in the one translation unit that uses CORE
/// (src/polygon_cgal.cpp).
///
/// CORE 5.5 reports every warning and error through one function,
/// `CORE::core_error`, which appends to `./Core_Diagnostics` in the working
/// directory and calls `std::exit(1)` when that file cannot be opened or the
/// report is an error; some of its callers `abort()` after it.  CORE has no
/// setting that routes or silences it (CGAL issue #1915 asked for one).  So
/// CORE's own definition is compiled under another name, never called, and
/// every call from CORE's headers binds to the function below, which has
/// internal linkage: it writes nothing, ends nothing, and no other program's
/// copy of CORE is affected.
///
/// What it does with a report (docs/reliability.md, "CGAL CORE"):
/// * "possible zero divisor!" is a warning of CORE's double filter: the
///   double approximation of a divisor is 0.0 (underflow or cancellation)
///   while the divisor is exactly non-zero (`CORE::operator/` checks its exact
///   sign before the division node exists).  The filter then holds NaN with an
///   infinite bound, which never passes its `isOK()` test, so every sign that
///   depends on it is computed exactly.  Harmless: counted
///   (`cgal_core_filter_warning_count()`), nothing else.
/// * Anything else means CORE could not go on as designed: it throws
///   `cgal_core_failure`, before the `exit` or `abort` that would follow, and
///   the caller (polygons_of) takes the polygon from its exact vertices.

#ifdef _CORE_COREAUX_H_
#error "cgal_core_quiet.hpp must be included before every CGAL CORE header"
#endif

// Everything CoreAux.h includes, first, so that the rename below touches
// CORE's own lines only.
#include <CGAL/assertions.h>
#include <CGAL/config.h>
#include <CGAL/export/CORE.h>
#include <CGAL/gmp.h>
#include <CGAL/tss.h>
#include <CGAL/use.h>

#include <cassert>
#include <cctype>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cgal_core_report.hpp"

#define core_error concur_unused_cgal_core_error  // CORE's definition, under a name nobody calls
#include <CGAL/CORE/CoreAux.h>
#undef core_error

namespace CORE {

// Internal linkage on purpose (see the file comment); found by every
// unqualified call in CORE's headers, all of which come after it.
[[maybe_unused]] static void core_error(std::string msg, std::string file, int lineno, bool err) {
  if (!err && msg == "possible zero divisor!") {
    ++concur::detail::cgal_core_filter_warning_count();
    return;
  }
  throw concur::detail::cgal_core_failure("CGAL CORE " + std::string(err ? "error" : "warning") + " (" + file + ":" +
                                          std::to_string(lineno) + "): " + msg);
}

}  // namespace CORE
