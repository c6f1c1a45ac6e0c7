#pragma once
/// @file prepared.hpp
/// The seam between concur::grasp and the exact layer (src/exact/): a grasp
/// prepared once for every judgment on it -- its exact planar data
/// (planar_data), the sign cascade over them (sign_oracle) and the
/// approximate map back to the object frame (plane_embedding).
///
/// Thread-safety: a prepared grasp is used by one thread (its parts complete
/// caches lazily); prepare one per judgment, as judge() does.

#include <array>
#include <memory>
#include <optional>
#include <utility>

#include "concur/grasp.hpp"
#include "exact/dw_frame.hpp"
#include "exact/embedding.hpp"
#include "exact/oracle.hpp"
#include "exact/planar.hpp"
#include "exact/predicates.hpp"

namespace concur::detail {

/// The exact layer's view of a grasp's numbers (no copies; g must outlive it).
planar_input input_of(const grasp& g);

class prepared {
 public:
  /// `from_doubles = false` forces the integer setup, `filter = false`
  /// leaves the filter out of every sign, `ladder = false` the double-word
  /// and MPFR stages, `interval_stage = false` the double interval (tests: all
  /// three false, every sign exact).  `g` must outlive it.
  explicit prepared(const grasp& g, bool from_doubles = true, bool filter = true, bool ladder = true,
                    bool interval_stage = true)
      : grasp_(g), data_(input_of(g), from_doubles, embedding_), oracle_(data_, filter, ladder, interval_stage) {
    // The double-word stage of the signs reads dw()'s balls (this outlives
    // oracle_, its member).
    oracle_.set_ball_frame_source(
        [](const void* self) {
          const dw_setup* s = static_cast<const prepared*>(self)->dw();
          return s ? &s->f : nullptr;
        },
        this);
  }
  /// Not from a temporary: the lazy setup reads the grasp's numbers after
  /// construction.
  explicit prepared(const grasp&&, bool = true, bool = true, bool = true, bool = true) = delete;
  prepared(const prepared&) = delete;
  prepared& operator=(const prepared&) = delete;

  const planar_data& data() const { return data_; }
  const sign_oracle& signs() const { return oracle_; }
  const plane_embedding& embedding() const { return embedding_; }

  /// The exact sign of a predicate (predicates.hpp) through the cascade.
  template <class Pred>
  [[gnu::always_inline]] certified_sign sign(const Pred& pred) const {
    return oracle_.sign(pred);
  }
  /// As above with the caller's quick filter value of the predicate's own
  /// expression (sign_oracle::sign).
  template <class Pred>
  [[gnu::always_inline]] certified_sign sign(const Pred& pred, const filtered& quick) const {
    return oracle_.sign(pred, quick);
  }
  template <class Pred, class QuickInterval>
  [[gnu::always_inline]] certified_sign sign(const Pred& pred, const filtered& quick,
                                             QuickInterval&& quick_interval) const {
    return oracle_.sign(pred, quick, std::forward<QuickInterval>(quick_interval));
  }

  // Shorthands for the parts' most used members.
  const sector_exact& sector(int i) const { return data_.sector(i); }
  bool all_sectors_exist() const { return data_.all_sectors_exist(); }
  const frame<filtered>& filter_frame() const { return oracle_.filter_frame(); }
  bool filter_ok() const { return oracle_.filter_ok(); }
  const frame<interval>& interval_frame() const { return data_.interval_frame(); }
  const frame<element>& exact_frame() const { return oracle_.exact_frame(); }
  /// The interval frame's numbers in MPFR intervals (ladder_precision bits).
  const frame<mp_interval>& mp_frame() const { return *oracle_.mp_frame(); }
  long apex_exponent() const { return data_.apex_exponent(); }

  /// Contact i's position as doubles: the inputs themselves when they are
  /// doubles, else nearest doubles of the grasp's.  Exactness: approximation.
  std::array<double, 3> approx_position(int i) const;
  /// The grasp prepared.
  const grasp& source() const { return grasp_; }

  /// Vertex v's point P / W in the ladder's MPFR frame (mp_frame()), both
  /// quotients enclosed, computed once per vertex of the grasp (the vertex
  /// approximations, the certified area and the printed vertices read it);
  /// null when W's enclosure holds 0.
  const vec2<mp_interval>* mp_point(const vertex& v) const;
  /// The frame and its map to the object frame in double-word balls
  /// (dw_frame.hpp), built on first use; null when a number fell out of the
  /// balls' range.
  const dw_setup* dw() const;
  /// The same setup when its frame's balls (`f`) are in range, though its
  /// map to the object frame may not be (dw() is then null): the Boolean
  /// polygon's sweep reads only the frame.
  const dw_setup* dw_frame() const;
  /// Vertex v's point P / W in dw()'s frame (dw() must be non-null), once
  /// per vertex of the grasp (the area and the printed vertices read it).
  const vec2<dw_ball>& dw_point(const vertex& v) const;

 private:
  struct mp_point_slot {
    bool ok = false;
    vec2<mp_interval> p;
  };
  const grasp& grasp_;
  // mp_point's cache: by the vertex's ordered pair of lines (9 x 9), then
  // the three apexes; allocated on first use.
  mutable std::unique_ptr<std::array<std::unique_ptr<mp_point_slot>, 84>> mp_points_;
  mutable std::unique_ptr<dw_setup> dw_;  // dw()'s, on first use
  // dw_point's cache, keyed as mp_point's.
  mutable std::unique_ptr<std::array<std::optional<vec2<dw_ball>>, 84>> dw_points_;
  plane_embedding embedding_;  // filled by data_'s setup
  planar_data data_;
  sign_oracle oracle_;
};

}  // namespace concur::detail
