#pragma once
/// @file critical_events.hpp
/// The events of the critical friction coefficient (docs/critical-friction.md
/// §2): sector appearances, pinches, concurrency of three boundary lines,
/// parallel boundaries, each the vanishing of an integer polynomial in
/// u = mu^2 (lambda^2 for per-contact grasps); the concurrency polynomial on
/// demand, interval arithmetic that rules concurrency out of a bracket, and
/// the naming of the boundaries an event involves.

#include <gmpxx.h>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "concur/critical_friction.hpp"
#include "exact/polynomial.hpp"
#include "exact/roots.hpp"

namespace concur::detail {

struct event_source {
  friction_event kind;
  std::vector<int> contacts;  // 1-based
  /// Its polynomial in u; the concurrency one is computed on first use
  /// (polynomial_of): most grasps never need it.
  mutable int_polynomial polynomial;
  mutable bool pending = false;
};

struct grasp_events {
  bool some_sector_never = false;  ///< s_i = 0 or mu_i = 0: no sector for any scale
  mpq_class threshold;             ///< max_i of the appearance values: no sector below it
  std::vector<event_source> sources;
  // For naming the boundaries of an event: c(s_i, x), c(w_i, x) for x the
  // edges e_ij (edge[i][j]) and the other sectors' s_j, w_j, and R_i(u).
  std::array<std::array<mpz_class, 3>, 3> edge_alpha, edge_beta;  // [i][j]: c(s_i, e_ij), c(w_i, e_ij)
  std::array<std::array<std::array<mpz_class, 4>, 3>, 3> pair;    // [i][j]: c(s_i,s_j), c(w_i,s_j), c(s_i,w_j), c(w_i,w_j)
  std::array<poly::upoly, 3> radicand;
};

/// The scale directions m_i: 1 for a grasp-wide mu, mu_i for per-contact grasps.
std::array<mpq_class, 3> directions(const grasp& g, friction_parameter& parameter);

/// Every event of g for the scale directions m (`parallel`: also the
/// parallel-boundary events, for mu_T*).
/// @throws std::invalid_argument when an event polynomial is wider than the
///         limit (numbers of widely mixed magnitudes).
grasp_events events_of(const grasp& g, const std::array<mpq_class, 3>& m, bool parallel);

/// The polynomial of source k (the concurrency one computed on first use).
/// @throws std::invalid_argument as events_of.
const int_polynomial& polynomial_of(const grasp_events& ev, std::size_t k);

/// Whether interval arithmetic proves no concurrency for u in [low, high].
bool concurrency_excluded(const grasp_events& ev, const mpq_class& low, const mpq_class& high);

/// Which boundaries take part in event e at the root: "+"/"-" per sector
/// (friction_event_info::boundaries), or "" when not exactly one pattern.
std::string name_boundaries(const event_source& e, const real_root& root, const grasp_events& ev);

}  // namespace concur::detail
