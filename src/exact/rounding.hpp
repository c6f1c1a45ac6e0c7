#pragma once
/// @file rounding.hpp
/// The processor's rounding mode set for a scope: upward for the interval
/// stage, to nearest for the double-word stage.

#include <CGAL/FPU.h>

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

/// Rounding upward (the interval stage).
using upward_rounding = rounding_scope<CGAL_FE_UPWARD>;
/// Rounding to nearest (the double-word stage).
using nearest_rounding = rounding_scope<CGAL_FE_TONEAREST>;

}  // namespace concur::detail
