#pragma once
/// @file pyramid.hpp
/// The pyramid model's sector: a polyhedral friction cone P (contact::edges)
/// cut by the contact plane, P ∩ K^perp, in the planar data's terms.

#include <gmpxx.h>

#include <array>
#include <vector>

#include "exact/planar.hpp"

namespace concur::detail {

/// Fills `se` (exists, tangent, tie, s, w, d = 1, boundary3, pyramid_edges)
/// for the pyramid spanned by `edges`, given the integer
/// contact-plane normal `k` (kk = |k|^2) and the planar map
/// M(x) = (2^iso x.u, x.v) of planar.hpp.
///
/// The sector exists iff some edge has e.K > 0 and some e.K < 0 (the plane
/// meets the pyramid's interior; the pyramid is solid and pointed, which
/// concur::grasp checks); it is tangent when it does not but an edge lies in
/// the plane (the plane touches P along a ray or a face).  Its boundaries
/// are the extreme directions of {e_j : e_j.K = 0} together with
/// (e_a.K) e_b - (e_b.K) e_a for e_a.K > 0 > e_b.K, the points where the
/// plane crosses the 2-faces cone(e_a, e_b) (docs/pyramids.md).
/// Exactness: exact (integers).
/// Cost: O(m^2) integer operations, m <= max_pyramid_edges.
void pyramid_sector(const std::vector<std::array<mpq_class, 3>>& edges, const std::array<mpz_class, 3>& k,
                    const mpz_class& kk, const std::array<mpz_class, 3>& u, const std::array<mpz_class, 3>& v,
                    long iso, sector_exact& se);

}  // namespace concur::detail
