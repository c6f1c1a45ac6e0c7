#pragma once
/// @file oracle.hpp
/// The one cascade every sign of concur goes through: a predicate (a function
/// object over a frame, predicates.hpp) is evaluated in the filter, then in
/// double intervals, then in the double-word filter (about 106 bits,
/// double_word.hpp), then in MPFR intervals (ladder_precision bits), then
/// exactly, each stage only when the one before
/// proves no sign.
///
/// Exactness: every sign it returns is exact.  The filter's bound is proved
/// in field.hpp (and docs/math.md); the interval stage is rigorous in the
/// upward rounding mode; the double-word stage's bound is proved in
/// double_word.hpp (it sets rounding to nearest itself); the last stage is
/// exact integer or Q(sqrt) arithmetic.
/// Thread-safety: an oracle keeps lazily built exact frames, a fallback
/// count and the rounding mode of an upward_scope in mutable members: one
/// thread at a time (every judgment builds its own).

#include <memory>
#include <optional>

#include "exact/frame.hpp"
#include "exact/ladder.hpp"
#include "exact/planar.hpp"
#include "exact/sign.hpp"

namespace concur::detail {

class sign_oracle {
 public:
  /// `filter = false` leaves the filter stage out of every sign, `ladder =
  /// false` the double-word and MPFR stages, `interval_stage = false` the double
  /// interval stage (tests: with all three false every sign is exact).
  explicit sign_oracle(const planar_data& data, bool filter = true, bool ladder = true, bool interval_stage = true);
  sign_oracle(const sign_oracle&) = delete;
  sign_oracle& operator=(const sign_oracle&) = delete;

  /// Where the double-word stage's inputs come from first: `source(context)`
  /// gives the grasp's frame of double-word balls (dw_frame.hpp, the printed
  /// approximations' frame of the same numbers, which the grasp builds
  /// anyway), or null.  Without a source, or when its frame is null or out
  /// of the stage's range, the inputs come from mp_frame()
  /// (make_double_word_frame).  Set before the first sign.
  using ball_frame_source = const frame<dw_ball>* (*)(const void* context);
  void set_ball_frame_source(ball_frame_source source, const void* context) {
    ball_source_ = source;
    ball_context_ = context;
  }

  /// The exact sign of pred(frame<F>); requires all sectors to exist.
  template <class Pred>
  [[gnu::always_inline]] certified_sign sign(const Pred& pred) const {
    if (filter_ok_) {  // no rounding mode needed
      const uncertain_sign s = filtered_sign(pred(filter_frame_));
      if (s.is_certain()) {
        ++counts_.filter;
        return certified_sign::proved(s.value(), false);
      }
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
      if (s.is_certain()) {
        ++counts_.filter;
        return certified_sign::proved(s.value(), false);
      }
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
      if (s.is_certain_nonzero()) {
        ++counts_.filter;
        return {s.value(), tie_level::none};
      }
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
  /// The interval frame's scaling of the exact frame in MPFR intervals of
  /// ladder_precision bits (the ladder's last stage before exact
  /// arithmetic), built on first use; requires all sectors.
  const frame<mp_interval>* mp_frame() const;
  /// Whether the ladder is worth its frames for this grasp: the exact
  /// frame's integers exceed ladder_bits (below, exact arithmetic costs
  /// less than building the ladder's frames; docs/performance.md).
  bool ladder_pays() const;
  /// The exact frame over plain integers, when every direction is rational
  /// (planar_data::rational_directions()).
  const frame<exact_int>& rational_frame() const;
  /// How many signs neither double stage (filter, interval) settled: those
  /// of the double-word stage and of the exact one.
  int fallbacks() const { return counts_.double_word + counts_.mp_interval + counts_.exact; }
  /// How many signs each stage has settled.
  const sign_stage_counts& stage_counts() const { return counts_; }

 private:
  template <class Pred, class QuickInterval>
  certified_sign after_quick_filter(const Pred& pred, QuickInterval& quick_interval) const {
    {
      std::optional<CGAL::Protect_FPU_rounding<true>> guard;
      if (upward_depth_ == 0) guard.emplace();
      else ensure_upward();
      const uncertain_sign t = interval_ ? interval_sign(quick_interval()) : uncertain_sign::indeterminate();
      if (t.is_certain_nonzero()) {
        ++counts_.interval;
        return {t.value(), tie_level::none};
      }
    }
    return sign(pred);
  }

  template <class Pred>
  certified_sign beyond_filter(const Pred& pred) const {
    if (interval_) {
      // Setting the rounding mode costs several times an interval operation:
      // inside an upward_scope it is already set.
      std::optional<CGAL::Protect_FPU_rounding<true>> guard;
      if (upward_depth_ == 0) guard.emplace();
      else ensure_upward();
      const uncertain_sign s = interval_sign(pred(data_.interval_frame()));
      if (s.is_certain()) {
        ++counts_.interval;
        return certified_sign::proved(s.value(), false);
      }
    }
    const bool ladder = ladder_ && ladder_pays();
    if (const frame<double_word>* dw = ladder ? double_word_frame() : nullptr) {
      // A sign settled here is beyond the double stages: a near tie, as for
      // the exact stage (the tie levels do not depend on the ladder).
      const nearest_rounding nearest;
      const uncertain_sign s = double_word_sign(pred(*dw));
      if (s.is_certain()) {
        ++counts_.double_word;
        return certified_sign::proved(s.value(), true);
      }
    }
    if (const frame<mp_interval>* mp = ladder ? mp_frame() : nullptr) {
      const uncertain_sign s = mp_interval_sign(pred(*mp));
      if (s.is_certain()) {
        ++counts_.mp_interval;
        return certified_sign::proved(s.value(), true);
      }
    }
    ++counts_.exact;
    // All directions rational (every radicand a perfect square): plain
    // integers, no field elements.
    const int s = data_.rational_directions() ? detail::sign(pred(rational_frame())) : detail::sign(pred(exact_frame()));
    return certified_sign::proved(s, true);
  }

  /// The double-word frame, built on first use; null when out of its range.
  const frame<double_word>* double_word_frame() const;

  const planar_data& data_;
  frame<filtered> filter_frame_;
  bool filter_ok_ = false;
  bool ladder_ = true;
  bool interval_ = true;
  struct exact_state {
    radicands rad;
    frame<element> fr;
    explicit exact_state(const std::array<mpz_class, 3>& d) : rad(d) {}
  };
  mutable std::unique_ptr<exact_state> exact_;
  mutable std::unique_ptr<frame<exact_int>> rational_frame_;
  mutable std::unique_ptr<frame<double_word>> double_word_;
  ball_frame_source ball_source_ = nullptr;
  const void* ball_context_ = nullptr;
  mutable bool double_word_tried_ = false;
  mutable signed char ladder_pays_ = -1;  ///< unknown until first asked
  mutable std::unique_ptr<frame<mp_interval>> mp_;
  mutable sign_stage_counts counts_;
  mutable int upward_depth_ = 0;
  mutable bool switched_ = false;  ///< an upward_scope has set the mode
  mutable CGAL::FPU_CW_t saved_mode_{};
};

}  // namespace concur::detail
