#pragma once
/// @file criterion.hpp
/// The paper's existence criterion for the internal force concurrent polygon,
/// made precise (docs/design.md 1.1), decided exactly.

#include "concur/grasp.hpp"
#include "concur/tie_level.hpp"

#include <optional>
#include <vector>

namespace concur {

/// Location of a point against a closed sector.
enum class location { inside, boundary, outside };

/// One point of P_ij: the apex r_i, the apex r_j, or a crossing of the ray
/// L_i(side_i) with L_j(side_j) at positive parameters on both.
struct pair_point {
  enum class origin { apex_i, apex_j, crossing };
  origin kind = origin::crossing;
  int side_i = 0;  ///< for crossings: 0 = ray along d_i-, 1 = along d_i+
  int side_j = 0;
  location against_k = location::outside;  ///< against the closed sector S_k
};

/// Step 4 for one cyclic permutation (i, j, k), 1-based as in the paper.
struct permutation_result {
  int i = 0, j = 0, k = 0;
  int inside = 0, boundary = 0, outside = 0;  ///< counts of distinct points of P_ij
  bool satisfied = false;                     ///< inside >= 1 or boundary >= 3
  std::vector<pair_point> points;             ///< the points of P_ij, classified
  /// How close its signs came to a tie (see judge_result::ties).
  tie_level tie = tie_level::none;
};

/// The paper's verdict.
///
/// `permutations` is empty when Step 1 fails, else holds (1,2,3), (2,3,1),
/// (3,1,2) in that order, all evaluated even after one fails.
/// `failed_step` is 1 (a sector is missing), 4 (some permutation unsatisfied)
/// or empty (verdict true).
/// Exactness: exact (filtered).
struct criterion_result {
  bool verdict = false;
  std::optional<int> failed_step;
  std::vector<permutation_result> permutations;
};

/// Runs the criterion on a grasp.  Exactness: exact (filtered).
criterion_result evaluate_criterion(const grasp& g);

}  // namespace concur
