#pragma once
/// @file rounding.hpp
/// The processor's rounding mode set for a scope: upward for the interval
/// stage, to nearest for the double-word stage.

#include <CGAL/FPU.h>

#include <cfenv>

namespace concur::detail {

/// Rounding mode `Mode` to the end of the scope; switches (and switches
/// back) only when the mode is another, since a switch costs several
/// interval operations.
template <CGAL::FPU_CW_t Mode>
class rounding_scope {
 public:
  rounding_scope() : old_(CGAL::FPU_get_cw()), set_(old_ != Mode) {
    if (set_) CGAL::FPU_set_cw(Mode);
  }
  ~rounding_scope() {
    if (set_) CGAL::FPU_set_cw(old_);
  }
  rounding_scope(const rounding_scope&) = delete;
  rounding_scope& operator=(const rounding_scope&) = delete;

 private:
  CGAL::FPU_CW_t old_;
  bool set_;
};

/// Rounding to nearest to the end of the scope in every unit that rounds:
/// the SSE unit that CGAL's scopes set, and the x87 unit (long double), which
/// they leave alone (std::fesetround sets both).  For a whole judgment,
/// whatever the caller's mode.
class nearest_everywhere {
 public:
  nearest_everywhere() : old_(std::fegetround()) {
    if (old_ != FE_TONEAREST) std::fesetround(FE_TONEAREST);
  }
  ~nearest_everywhere() {
    if (old_ != FE_TONEAREST) std::fesetround(old_);
  }
  nearest_everywhere(const nearest_everywhere&) = delete;
  nearest_everywhere& operator=(const nearest_everywhere&) = delete;

 private:
  int old_;
};

/// Rounding upward (the interval stage).
using upward_rounding = rounding_scope<CGAL_FE_UPWARD>;
/// Rounding to nearest (the double-word stage).
using nearest_rounding = rounding_scope<CGAL_FE_TONEAREST>;

}  // namespace concur::detail
