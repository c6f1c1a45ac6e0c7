#pragma once
/// @file oracle.hpp
/// The one cascade every sign of concur goes through: a predicate (a function
/// object over a frame, predicates.hpp) is evaluated in the filter, then in
/// double intervals, then exactly, each stage only when the one before
/// proves no sign.
///
/// Exactness: every sign it returns is exact.  The filter's bound is proved
/// in field.hpp (and docs/math.md); the interval stage is rigorous in the
/// upward rounding mode; the last stage is exact integer or Q(sqrt) arithmetic.
/// Thread-safety: an oracle keeps lazily built exact frames, a fallback
/// count and the rounding mode of an upward_scope in mutable members: one
/// thread at a time (every judgment builds its own).

#include <memory>
#include <optional>

#include "exact/frame.hpp"
#include "exact/planar.hpp"
#include "exact/sign.hpp"

namespace concur::detail {

class sign_oracle {
 public:
  /// `filter = false` leaves the filter stage out of every sign (tests).
  explicit sign_oracle(const planar_data& data, bool filter = true);
  sign_oracle(const sign_oracle&) = delete;
  sign_oracle& operator=(const sign_oracle&) = delete;

  /// The exact sign of pred(frame<F>); requires all sectors to exist.
  template <class Pred>
  [[gnu::always_inline]] certified_sign sign(const Pred& pred) const {
    if (filter_ok_) {  // no rounding mode needed
      const uncertain_sign s = filtered_sign(pred(filter_frame_));
      if (s.is_certain()) return certified_sign::proved(s.value(), false);
    }
    return beyond_filter(pred);
  }

  /// As sign(pred), where `quick` is the filter's value of pred's own
  /// expression computed by the caller from subexpressions it shares with
  /// other predicates (the predicate's eval() on cached filter values): the
  /// filter stage is not evaluated again.  `quick` is only read when
  /// filter_ok().
  template <class Pred>
  [[gnu::always_inline]] certified_sign sign(const Pred& pred, const filtered& quick) const {
    if (filter_ok_) {
      const uncertain_sign s = filtered_sign(quick);
      if (s.is_certain()) return certified_sign::proved(s.value(), false);
    }
    return beyond_filter(pred);
  }

  /// As sign(pred), first from a rearrangement of pred's polynomial on
  /// subexpressions the caller shares (point_against_line::expanded): its
  /// filter value `quick`, then its interval value `quick_interval()`
  /// (called in upward rounding, only when the filter proves nothing).  A
  /// non-zero sign from either settles; otherwise pred's own cascade runs
  /// (and reports an exact zero, or a near tie, itself).
  template <class Pred, class QuickInterval>
  [[gnu::always_inline]] certified_sign sign(const Pred& pred, const filtered& quick,
                                             QuickInterval&& quick_interval) const {
    if (filter_ok_) {
      const uncertain_sign s = filtered_sign(quick);
      if (s.is_certain_nonzero()) return {s.value(), tie_level::none};
      if (!s.is_certain()) return after_quick_filter(pred, quick_interval);
    }
    return sign(pred);
  }

  /// Rounding upward for a region of many signs (the interval stage needs
  /// it; the filter and the exact stage do not care).  Lazy: the mode is
  /// switched on the first sign that reaches the interval stage (or
  /// ensure_upward()), and restored when the outermost scope ends.
  /// Approximations that use libm or MPFR must set their own mode inside.
  class upward_scope {
   public:
    explicit upward_scope(const sign_oracle& o) : o_(o) { ++o_.upward_depth_; }
    ~upward_scope() {
      if (--o_.upward_depth_ == 0 && o_.switched_) {
        CGAL::FPU_set_cw(o_.saved_mode_);
        o_.switched_ = false;
      }
    }
    upward_scope(const upward_scope&) = delete;
    upward_scope& operator=(const upward_scope&) = delete;

   private:
    const sign_oracle& o_;
  };
  /// Inside an upward_scope: rounding upward from here to the scope's end
  /// (for interval arithmetic the caller does itself).
  void ensure_upward() const {
    if (upward_depth_ > 0 && !switched_) {
      saved_mode_ = CGAL::FPU_get_and_set_cw(CGAL_FE_UPWARD);
      switched_ = true;
    }
  }

  /// The filter's frame (the interval frame's scale); usable only when
  /// filter_ok() (every enclosure finite).
  const frame<filtered>& filter_frame() const { return filter_frame_; }
  bool filter_ok() const { return filter_ok_; }
  const frame<interval>& interval_frame() const { return data_.interval_frame(); }
  /// The exact frame over Q(sqrt D1, sqrt D2, sqrt D3).
  const frame<element>& exact_frame() const;
  /// The exact frame over plain integers, when every direction is rational
  /// (planar_data::rational_directions()).
  const frame<exact_int>& rational_frame() const;
  /// How many signs have needed the exact stage.
  int fallbacks() const { return fallbacks_; }

 private:
  template <class Pred, class QuickInterval>
  certified_sign after_quick_filter(const Pred& pred, QuickInterval& quick_interval) const {
    {
      std::optional<CGAL::Protect_FPU_rounding<true>> guard;
      if (upward_depth_ == 0) guard.emplace();
      else ensure_upward();
      const uncertain_sign t = interval_sign(quick_interval());
      if (t.is_certain_nonzero()) return {t.value(), tie_level::none};
    }
    return sign(pred);
  }

  template <class Pred>
  certified_sign beyond_filter(const Pred& pred) const {
    {
      // Setting the rounding mode costs several times an interval operation:
      // inside an upward_scope it is already set.
      std::optional<CGAL::Protect_FPU_rounding<true>> guard;
      if (upward_depth_ == 0) guard.emplace();
      else ensure_upward();
      const uncertain_sign s = interval_sign(pred(data_.interval_frame()));
      if (s.is_certain()) return certified_sign::proved(s.value(), false);
    }
    ++fallbacks_;
    // All directions rational (every radicand a perfect square): plain
    // integers, no field elements.
    const int s = data_.rational_directions() ? detail::sign(pred(rational_frame())) : detail::sign(pred(exact_frame()));
    return certified_sign::proved(s, true);
  }

  const planar_data& data_;
  frame<filtered> filter_frame_;
  bool filter_ok_ = false;
  struct exact_state {
    radicands rad;
    frame<element> fr;
    explicit exact_state(const std::array<mpz_class, 3>& d) : rad(d) {}
  };
  mutable std::unique_ptr<exact_state> exact_;
  mutable std::unique_ptr<frame<exact_int>> rational_frame_;
  mutable int fallbacks_ = 0;
  mutable int upward_depth_ = 0;
  mutable bool switched_ = false;  ///< an upward_scope has set the mode
  mutable CGAL::FPU_CW_t saved_mode_{};
};

}  // namespace concur::detail
