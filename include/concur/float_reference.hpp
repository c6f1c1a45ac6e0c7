#pragma once
/// @file float_reference.hpp
/// The paper's algorithm as a careful user writes it: doubles, acos/atan, an
/// epsilon.  It is what users validate against concur's exact `judge`, and the
/// baseline of the benchmarks.  Nothing here is exact.

#include <array>
#include <optional>
#include <vector>

#include "concur/float_options.hpp"
#include "concur/grasp.hpp"
#include "concur/judge.hpp"
#include "concur/polygon.hpp"

namespace concur::float_reference {

/// A grasp in doubles: positions, inward normals, mu (per-contact mu < 0 means
/// "use the grasp's").
struct grasp {
  std::array<std::array<double, 3>, 3> position, inward_normal;
  double mu = 0;
  std::array<double, 3> contact_mu = {-1, -1, -1};
  /// Contact i's pyramid edges (the pyramid model), empty for its circular cone.
  std::array<std::vector<std::array<double, 3>>, 3> edges;
};

struct sector {
  bool exists = false;
  double delta_deg = 0, half_angle_deg = 0;
};

struct permutation {
  int i = 0, j = 0, k = 0, inside = 0, boundary = 0, outside = 0;
  bool satisfied = false;
};

/// A convex region found by float vertex enumeration.
struct region {
  polygon_kind kind = polygon_kind::empty;
  bool bounded = true;
  std::optional<double> area;
  std::vector<std::array<double, 3>> vertices;  ///< object frame, counter-clockwise
};

/// Exactness: none.  Double approximations throughout, with `epsilon`.
struct result {
  std::array<sector, 3> sectors;
  bool verdict = false;
  int failed_step = 0;  ///< 0 when the verdict is true
  std::vector<permutation> permutations;
  region polygon, equilibrium;  ///< S1 ∩ S2 ∩ S3, and within the contact triangle
  bool force_closure = false;
  std::optional<std::array<std::array<double, 3>, 3>> forces;  ///< a witness
};

/// Runs the paper's Steps 1-5.  Never throws: degenerate input (collinear
/// contacts, zero normals) gives verdict false at Step 1.
result judge(const grasp& g, const options& opt = {});

}  // namespace concur::float_reference

namespace concur {

/// The float reference's view of a grasp: every number rounded to the
/// nearest double.  @throws std::invalid_argument when one overflows.
float_reference::grasp to_doubles(const grasp& g);

/// A float reference result in the shape of an exact judgment (for output):
/// tangent is never reported, cross_check compares the float verdicts.
judge_result as_judgment(const float_reference::result& r);

}  // namespace concur
