#pragma once
/// @file generate.hpp
/// Reproducible certified test grasps for validating float implementations.

#include "concur/grasp.hpp"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace concur {

enum class generate_kind {
  random,      ///< small rationals, normals roughly towards the centroid
  degenerate,  ///< exactly degenerate: a point of P_ij on a boundary, a tangent sector, T a point or a segment
  near,        ///< a degenerate grasp with one coordinate moved by a relative 1e-14 (rationally)
  tangent,     ///< one sector exactly tangent to the contact plane
  /// A force-closure tie: mu equals the grasp's rational critical coefficient
  /// mu* exactly (docs/critical-friction.md), so the grasp is not
  /// force-closure and is for any larger mu.  Constructions with a known
  /// closed form (tilted normals, a two-finger pinch, normals rotated by a
  /// rational-tangent angle), placed in a random rational pose; mu* is
  /// computed exactly (critical_mu) and must agree with the closed form.
  fc_tie
};

/// The grasps of one kind from one seed, one at a time (memory flat in the
/// count): the n-th call of next() gives the n-th grasp of
/// generate(kind, count, seed) for every count > n.
class generator {
 public:
  generator(generate_kind kind, std::uint32_t seed);
  grasp next();

 private:
  generate_kind kind_;
  std::mt19937 rng_;
};

/// `count` grasps of the kind from `seed`; the same arguments give the same
/// grasps on every run.  Degenerate constructions are placed in a random
/// rational rotation and translation of space.  Exactness: exact.
std::vector<grasp> generate(generate_kind kind, std::size_t count, std::uint32_t seed);

/// One JSON Lines record per grasp: {"id", "mu", "contacts"} with every
/// number an exact string ("p/q"), and "certified": concur's judgment.
/// With `outward_normals`, every normal is written negated (pointing out of
/// the object) and the judgment is g's: read the file with --outward-normals.
std::string certified_record(const std::string& id, const grasp& g, bool outward_normals = false);

/// The grasp of the binary64 values nearest to g's numbers: what float code
/// reads from g's file.  @throws std::invalid_argument naming the field when
/// a number overflows, or when the rounded grasp is not valid (its contacts
/// rounded onto one line, a normal rounded to zero).
grasp rounded_to_doubles(const grasp& g);

/// g with an m-edge pyramid at every contact (the pyramid model, docs/pyramids.md),
/// as float code builds one: edge j is n + mu (cos t_j a + sin t_j b),
/// t_j = 2 pi j / m, for the unit normal n and an orthonormal a, b across it
/// (mu the contact's, capped at 1e6), computed in doubles.  The edges are
/// those doubles exactly, so the pyramid is inscribed in the circular cone
/// only approximately; the judgment is of the pyramid as written.
/// @throws std::invalid_argument when m is outside [3, max_pyramid_edges], or
///         naming the field when an edge comes out invalid.
grasp with_pyramids(const grasp& g, std::size_t m);

/// Whether every number of g is a binary64 value exactly.
bool holds_only_doubles(const grasp& g);

/// As certified_record for a grasp of binary64 values (rounded_to_doubles):
/// every number a JSON number, the shortest decimal that reads back as that
/// binary64 value (std::to_chars), and "certified" the judgment of exactly
/// those values.  Read such a file with --as-double: each decimal then
/// rounds back to the value certified (read exactly, 0.1 would be 1/10).
/// @throws std::invalid_argument when g holds a number that is not a double.
std::string certified_double_record(const std::string& id, const grasp& g, bool outward_normals = false);

}  // namespace concur
