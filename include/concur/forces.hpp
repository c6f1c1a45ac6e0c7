#pragma once
/// @file forces.hpp
/// Internal forces of three point contacts and exact force closure
/// (docs/design.md 1.3, erratum 4; docs/forces.md).

#include "concur/grasp.hpp"
#include "concur/tie_level.hpp"

#include <array>
#include <optional>
#include <string>

namespace concur {

/// Where the lines of action of three balanced internal forces meet.
enum class lines_meet { point, parallel };

/// A strictly admissible internal force system.
///
/// Internal forces are spanned by the triangle edges e_ij = r_j - r_i:
/// f_1 = a12 e12 + a13 e13, f_2 = -a12 e12 + a23 e23, f_3 = -a13 e13 - a23 e23;
/// they balance in force and moment by construction.  The witness is the sum
/// of the extreme rays of the closed cone of admissible a, hence well inside.
struct internal_force_witness {
  /// f_1, f_2, f_3 in the object frame, scaled so the largest has length 1
  /// (at any input scale).  Exactness: double approximation of an exact
  /// interior solution, as a rule each coordinate the double nearest to the
  /// exact normalised force (the same doubles at any input scale; docs/cli.md
  /// says when not); each f_i, read as the exact value of its doubles, is
  /// checked exactly to lie strictly inside contact i's friction cone
  /// (circular: |f|^2 |n|^2 < (1 + mu^2) (f.n)^2 and f.n > 0; pyramid:
  /// strictly inside every face plane) before it is given.
  std::array<std::array<double, 3>, 3> forces;
  /// False when no double triple passing that check was found (a cone
  /// narrower than double resolution around the solution): `forces` is then
  /// not a witness and is not printed (docs/cli.md).  Exactness: exact.
  bool forces_inside = true;
  /// The edge coefficients (a12, a13, a23) of the same solution, same scale
  /// (f_1 = a12 (r_2 - r_1) + a13 (r_3 - r_1), ...).  Exactness: double
  /// approximation, as a rule the double nearest to the exact coefficient of
  /// the forces above (docs/cli.md).
  std::array<double, 3> coefficients;
  /// Whether the three lines of action meet in a point or are parallel.
  /// Exactness: exact.
  lines_meet meet = lines_meet::point;
  /// The meeting point (when meet == point).  Exactness: double approximation.
  std::optional<std::array<double, 3>> point;
  /// For each coordinate of `point` beyond binary64's normal range, its
  /// decimal (17 significant digits); "" otherwise (as polygon_result::vertex_decimals).
  std::array<std::string, 3> point_decimal{};
  /// Whether that point lies in the closed contact triangle.  Exactness: exact.
  std::optional<bool> point_in_triangle;
};

/// Force closure: every sector exists and some internal force puts every
/// contact force strictly inside its sector, cross(d_i-, f_i) > 0 and
/// cross(f_i, d_i+) > 0 (the friction cone's interior within the plane).
/// Decided exactly by Gordan's theorem: the six homogeneous strict
/// inequalities G a > 0 are feasible iff the origin is not in the convex hull
/// of the rows of G.
struct force_closure_result {
  bool force_closure = false;                      ///< Exactness: exact (filtered).
  std::optional<internal_force_witness> witness;  ///< present iff force_closure
  /// How close the decision came to a tie (see judge_result::ties).
  tie_level decision_tie = tie_level::none;
};

/// Decides force closure of a grasp and gives a witness.
force_closure_result decide_force_closure(const grasp& g);

}  // namespace concur
