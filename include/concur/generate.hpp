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
  tangent      ///< one sector exactly tangent to the contact plane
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
std::string certified_record(const std::string& id, const grasp& g);

}  // namespace concur
