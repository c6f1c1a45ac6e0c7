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

/// The facets of the pyramid cone(edges), as integer normals h pointing
/// inwards (h.e >= 0 for every edge, 0 for the facet's own), one per facet,
/// in order around the cone; `normal` is the contact's (every e.normal > 0,
/// and the edges not coplanar: concur::grasp checks both).  A vector lies
/// strictly inside the pyramid exactly when h.x > 0 for every facet.  Empty
/// when the edges do not span a solid pointed cone around `normal`.
/// Gift wrapping on the edges' central projection onto x.normal = 1, whose
/// orientation is sign det(e_a, e_b, e_c): O(m f) integer operations for f
/// facets (at most m^2), not the O(m^3) of testing every pair of edges.
/// The edges that span the pyramid's facets, one per facet corner, in order
/// around the cone: facet k lies on e[hull[k]] and e[hull[k + 1]] (cyclic),
/// with (e[hull[k]] x e[hull[k + 1]]).x >= 0 inside.  Edges inside the
/// cone or on a facet between two corners are left out.  Empty when the
/// edges do not span a solid pointed cone around `normal`.
std::vector<std::size_t> pyramid_hull(const std::vector<std::array<mpq_class, 3>>& edges,
                                      const std::array<mpq_class, 3>& normal);
std::vector<std::array<mpz_class, 3>> pyramid_facets(const std::vector<std::array<mpq_class, 3>>& edges,
                                                     const std::array<mpq_class, 3>& normal);

}  // namespace concur::detail
