#pragma once
/// @file certificate.hpp
/// Certificates of the force-closure verdict that anyone can check with a few
/// rational multiplications, without concur (docs/certificates.md).
///
/// Force closure, as concur decides it, is the existence of three balanced
/// contact forces (zero net force, zero net moment), each strictly inside its
/// friction cone.  Either kind of certificate below proves its verdict from
/// that definition alone:
///
/// - **internal_forces** (force closure): exact rational forces f_1, f_2, f_3
///   with sum f_i = 0 and sum r_i x f_i = 0, each strictly inside its cone
///   (circular: f.n > 0 and |f|^2 |n|^2 < (1 + mu^2) (f.n)^2; pyramid:
///   f = sum_j w_j e_j with every weight w_j > 0).
/// - **rigid_motion** (not force closure): a velocity v and an angular
///   velocity omega, exact rationals, such that every contact's velocity
///   u_i = v + omega x r_i lies in the dual of its friction cone (circular:
///   u.n >= 0 and (1 + mu^2) (u.n)^2 >= mu^2 |u|^2 |n|^2; pyramid: u.e_j >= 0
///   for every edge) and some u_i is not zero.  Then every f_i strictly inside
///   its cone has u_i.f_i >= 0, > 0 for u_i != 0, while balanced forces have
///   sum u_i.f_i = v.(sum f_i) + omega.(sum r_i x f_i) = 0: no balanced
///   triple is strictly inside the cones.  (This is Gordan's alternative for
///   the cone of balanced forces; the rigid motions are its orthogonal
///   complement.)
///
/// An exact tie whose certificate needs irrational numbers (a concurrent
/// polygon shrunk to a point whose sector boundaries are irrational) has no
/// certificate of either form: kind none, with the reason.

#include "concur/grasp.hpp"
#include "concur/judge.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace concur {

/// Which certificate (see the file comment).
enum class certificate_kind {
  internal_forces,  ///< force closure: balanced forces strictly inside the cones
  rigid_motion,     ///< not force closure: a rigid motion in the cones' duals
  none              ///< no rational certificate of either form (`reason` says why)
};

/// A certificate of a force-closure verdict, in exact rationals, in the
/// grasp's own frame and normal convention (inward normals).
struct force_closure_certificate {
  certificate_kind kind = certificate_kind::none;
  /// internal_forces: f_1, f_2, f_3.
  std::array<vector_3, 3> forces{};
  /// internal_forces: for a pyramid contact i, the weights w_ij > 0 with
  /// f_i = sum_j w_ij e_ij (its edges in input order); empty for a circular
  /// cone.
  std::array<std::vector<rational>, 3> edge_weights{};
  /// rigid_motion: v and omega (u_i = v + omega x r_i).
  vector_3 velocity{}, angular_velocity{};
  /// rigid_motion: the contact (0-based) whose sector is missing, when that
  /// is the reason (the rigid motion is then a rotation about the line
  /// through the other two contacts).
  std::optional<int> missing_sector;
  /// none: why there is no certificate.
  std::string reason;
};

/// The certificate of `judged`'s force-closure verdict on `g` (judged =
/// judge(g)).  It is computed by a second exact method (the cone of
/// admissible internal forces and the cone of admissible rigid motions, in
/// the object frame over Q(sqrt D1, sqrt D2, sqrt D3), not the planar frame
/// the judgment uses), rounded to rationals when it is irrational at 64 to
/// 8192 bits, and checked exactly with check_certificate before it is
/// returned.
/// @throws std::logic_error if the second method contradicts the verdict.
/// Cost: a few hundred exact operations; pyramid contacts add the pyramid's
/// hull (O(m f) integer operations, m edges, f facets) and O(f) exact 3x3
/// determinants per attempt at positive weights.
/// Thread-safety: as judge().
force_closure_certificate certify_force_closure(const grasp& g, const judge_result& judged);
/// As above, judging g first.
force_closure_certificate certify_force_closure(const grasp& g);

/// Checks a certificate exactly against the definitions in the file comment
/// (none is never valid).  Returns the empty string when it is valid, and
/// otherwise what fails, naming the contact.
std::string check_certificate(const grasp& g, const force_closure_certificate& c);

/// The certificate as the CLI's "certificate" JSON object (docs/cli.md):
/// rationals as "p/q" strings.
std::string certificate_json(const force_closure_certificate& c);

}  // namespace concur
