#pragma once
/// @file judge.hpp
/// Everything concur decides about one grasp, computed in one pass.

#include "concur/criterion.hpp"
#include "concur/forces.hpp"
#include "concur/grasp.hpp"
#include "concur/polygon.hpp"
#include "concur/sector.hpp"

#include <array>

namespace concur {

/// The judgment of a grasp (docs/design.md section 3 without the JSON).
struct judge_result {
  std::array<sector_info, 3> sectors;
  criterion_result criterion;
  polygon_analysis polygons;  ///< concurrent and equilibrium polygons, cross-check
  force_closure_result forces;
  /// The paper's "the polygon exists": T is 2-dimensional.  Exactness: exact.
  bool exists() const { return polygons.concurrent.kind == polygon_kind::polygon; }
  /// How many predicate signs needed a fallback beyond doubles (neither the
  /// double filter nor the double interval could settle them): 0 on generic
  /// input.  The sum of stages.double_word, stages.mp_interval and
  /// stages.exact.
  int exact_fallbacks = 0;
  /// How many signs each stage of the cascade settled (docs/math.md 3b):
  /// the double filter, the double interval, the double-word filter, MPFR
  /// intervals, exact arithmetic.
  struct sign_stages {
    int filter = 0, interval = 0, double_word = 0, mp_interval = 0, exact = 0;
  } stages;
  /// How close each verdict's computation came to a tie (tie_level: none,
  /// near, exact).  Sector existence counts towards all three.
  struct tie_levels {
    tie_level criterion = tie_level::none, polygon = tie_level::none, force_closure = tie_level::none;
  } ties;
};

/// How to judge.
struct judge_settings {
  /// Build the concurrent polygon's boundary by CGAL Boolean intersection
  /// (the default).  When false (`judge --fast`) every field comes from the
  /// filtered exact layer alone: the same verdicts, kinds and vertices, the
  /// vertices ordered by angle about their centroid.
  bool boolean_polygon = true;
};

/// Judges a grasp.  Exactness: every bool is exact (filtered); angles are
/// labelled approximations.
/// Thread-safety: may run on many threads at once, on the same grasp or on
/// different ones (each call prepares its own state; docs/architecture.md).
/// Rounding: runs in rounding to nearest (SSE and x87) whatever the calling
/// thread's mode, which it restores: the result is the same in every mode
/// (so are frictional_sectors, analyse_polygons and decide_force_closure).
judge_result judge(const grasp& g, const judge_settings& settings = {});

}  // namespace concur
