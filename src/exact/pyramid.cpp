// The pyramid model's sector: the wedge a polyhedral friction cone leaves in
// the contact plane, exactly (docs/pyramids.md).
#include "exact/pyramid.hpp"

#include "exact/predicates.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace concur::detail {
namespace {

using z3 = std::array<mpz_class, 3>;
using z2 = std::array<mpz_class, 2>;

int cross_sign(const z2& a, const z2& b) { return sgn(mpz_class(a[0] * b[1] - a[1] * b[0])); }
long bits(const mpz_class& z) { return sgn(z) == 0 ? 0 : static_cast<long>(mpz_sizeinbase(z.get_mpz_t(), 2)); }

/// The positive integer multiple l x of a rational vector (l the lcm of its denominators).
z3 cleared(const std::array<mpq_class, 3>& x) {
  mpz_class l = x[0].get_den();
  for (int d = 1; d < 3; ++d) mpz_lcm(l.get_mpz_t(), l.get_mpz_t(), x[d].get_den_mpz_t());
  z3 z;
  for (int d = 0; d < 3; ++d) z[d] = l / x[d].get_den() * x[d].get_num();
  return z;
}

/// x divided by the gcd of its coordinates (a positive factor: the same direction).
void reduce(z3& x) {
  mpz_class g;
  mpz_gcd(g.get_mpz_t(), x[0].get_mpz_t(), x[1].get_mpz_t());
  mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), x[2].get_mpz_t());
  if (sgn(g) > 0 && g != 1)
    for (mpz_class& c : x) mpz_divexact(c.get_mpz_t(), c.get_mpz_t(), g.get_mpz_t());
}

bool same_direction(const z3& a, const z3& b) {  // parallel (in a pointed cone: the same direction)
  const z3 c = cross3(a, b);
  return sgn(c[0]) == 0 && sgn(c[1]) == 0 && sgn(c[2]) == 0;
}

}  // namespace

namespace {

/// Each edge's integer multiple (cleared of denominators).
std::vector<z3> cleared_edges(const std::vector<std::array<mpq_class, 3>>& edges) {
  std::vector<z3> e(edges.size());
  for (std::size_t j = 0; j < edges.size(); ++j) e[j] = cleared(edges[j]);
  return e;
}

/// pyramid_hull on the edges' integer multiples e (positive multiples: the
/// same cone).
std::vector<std::size_t> hull_of(const std::vector<z3>& e, const std::array<mpq_class, 3>& normal) {
  const std::size_t m = e.size();
  // Affine coordinates on the plane x.n = 1: x.u / x.n and x.v / x.n with
  // u, v and n independent (u = n x axis, v = n x u).
  const z3 n = cleared(normal);
  z3 u = cross3(n, z3{1, 0, 0});
  if (sgn(u[0]) == 0 && sgn(u[1]) == 0 && sgn(u[2]) == 0) u = cross3(n, z3{0, 1, 0});
  const z3 v = cross3(n, u);
  std::vector<mpz_class> eu(m), ev(m), en(m);
  for (std::size_t j = 0; j < m; ++j) {
    eu[j] = dot3(e[j], u);
    ev[j] = dot3(e[j], v);
    en[j] = dot3(e[j], n);  // > 0
  }
  // The start: the lexicographically least projected point, a vertex of the
  // projection's hull (comparing a / b with c / d, b, d > 0, as a d vs c b).
  auto less = [&](std::size_t a, std::size_t b) {
    const int x = cmp(mpz_class(eu[a] * en[b]), mpz_class(eu[b] * en[a]));
    if (x != 0) return x < 0;
    return cmp(mpz_class(ev[a] * en[b]), mpz_class(ev[b] * en[a])) < 0;
  };
  std::size_t start = 0;
  for (std::size_t j = 1; j < m; ++j)
    if (less(j, start)) start = j;
  // Around the hull: from vertex cur, the next is the candidate c with no
  // edge on the negative side of the plane (e_cur, e_c), the farthest one
  // when several lie on that plane (e_c then lies between e_cur and e_j:
  // (e_cur x e_c).(e_c x e_j) > 0).  The directions from a hull vertex span
  // less than a half-turn, so one pass finds it.
  std::vector<std::size_t> hull{start};
  std::size_t cur = start;
  for (std::size_t step = 0; step < m; ++step) {
    std::size_t c = m;
    z3 h;
    for (std::size_t j = 0; j < m; ++j) {
      if (c == m) {  // the first candidate: any edge along another direction
        if (!same_direction(e[cur], e[j])) {
          c = j;
          h = cross3(e[cur], e[c]);
        }
        continue;
      }
      // (An edge along e_cur has o = 0 and is not beyond e_c.)
      const int o = sgn(dot3(h, e[j]));
      if (o < 0 || (o == 0 && sgn(dot3(h, cross3(e[c], e[j]))) > 0)) {
        c = j;
        h = cross3(e[cur], e[c]);
      }
    }
    if (c == m) return {};  // every edge along one direction: not solid (concur::grasp refuses it)
    if (same_direction(e[c], e[start])) return hull.size() >= 3 ? hull : std::vector<std::size_t>{};
    hull.push_back(c);
    cur = c;
  }
  return {};  // not closed within m facets: not a solid pointed cone (concur::grasp refuses it)
}

}  // namespace

std::vector<std::size_t> pyramid_hull(const std::vector<std::array<mpq_class, 3>>& edges,
                                      const std::array<mpq_class, 3>& normal) {
  return hull_of(cleared_edges(edges), normal);
}

std::vector<z3> pyramid_facets(const std::vector<std::array<mpq_class, 3>>& edges,
                               const std::array<mpq_class, 3>& normal) {
  const std::vector<z3> e = cleared_edges(edges);
  const std::vector<std::size_t> hull = hull_of(e, normal);
  std::vector<z3> facets;
  for (std::size_t k = 0; k < hull.size(); ++k) facets.push_back(cross3(e[hull[k]], e[hull[(k + 1) % hull.size()]]));
  return facets;
}

void pyramid_sector(const std::vector<std::array<mpq_class, 3>>& edges, const z3& k, const mpz_class& kk, const z3& u,
                    const z3& v, long iso, sector_exact& se) {
  const std::size_t m = edges.size();
  se.pyramid_edges = m;
  const std::vector<z3> e = cleared_edges(edges);
  std::vector<mpz_class> c(m);  // e_j . K
  bool positive = false, negative = false, zero = false;
  // A near tie: every edge on one side is within 2^-50 of the plane
  // (relative to |e| |K|), where double evaluation could not tell its side.
  bool positive_far = false, negative_far = false;
  for (std::size_t j = 0; j < m; ++j) {
    c[j] = dot3(e[j], k);
    const int s = sgn(c[j]);
    const bool far = 2 * bits(c[j]) + 100 >= bits(dot3(e[j], e[j])) + bits(kk);
    positive = positive || s > 0;
    negative = negative || s < 0;
    zero = zero || s == 0;
    positive_far = positive_far || (s > 0 && far);
    negative_far = negative_far || (s < 0 && far);
  }
  const bool near = (positive && !positive_far) || (negative && !negative_far);
  auto map = [&](const z3& x) { return z2{mpz_class(dot3(x, u) << static_cast<mp_bitcnt_t>(iso)), dot3(x, v)}; };

  // The candidates: edges in the plane, and the plane's crossings of the
  // pairs on opposite sides (positive combinations of edges, never 0: the
  // pyramid is pointed).
  std::vector<z3> candidates;
  for (std::size_t j = 0; j < m; ++j)
    if (sgn(c[j]) == 0) candidates.push_back(e[j]);
  if (positive && negative)
    for (std::size_t a = 0; a < m; ++a) {
      if (sgn(c[a]) <= 0) continue;
      for (std::size_t b = 0; b < m; ++b) {
        if (sgn(c[b]) >= 0) continue;
        z3 x;
        for (int d = 0; d < 3; ++d) x[d] = c[a] * e[b][d] - c[b] * e[a][d];
        candidates.push_back(std::move(x));
      }
    }

  se.d = 0;
  if (!(positive && negative)) {  // the plane misses the interior: it touches P (tangent) or meets only the apex
    se.exists = false;
    se.tangent = zero;
    se.tie = zero ? tie_level::exact : near ? tie_level::near : tie_level::none;
    if (zero) {  // the ray (or a direction inside the face) it touches P along
      z3 sum = {0, 0, 0};
      for (const z3& x : candidates)
        for (int d = 0; d < 3; ++d) sum[d] += x[d];
      reduce(sum);
      se.s = map(sum);
    }
    return;
  }
  // The wedge is pointed (inside P), so orientation orders its directions:
  // one pass keeps the clockwise-most (b-) and the counter-clockwise-most (b+).
  std::vector<z2> planar;
  planar.reserve(candidates.size());
  for (const z3& x : candidates) planar.push_back(map(x));
  std::size_t lo = 0, hi = 0;
  for (std::size_t t = 1; t < planar.size(); ++t) {
    if (cross_sign(planar[hi], planar[t]) > 0) hi = t;
    if (cross_sign(planar[t], planar[lo]) > 0) lo = t;
  }
  z3 minus_dir = candidates[lo], plus_dir = candidates[hi];
  reduce(minus_dir);
  reduce(plus_dir);
  const z2 mm = map(minus_dir), mp = map(plus_dir);
  // A solid pyramid crossed by the plane leaves a 2-dimensional wedge.
  assert(cross_sign(mm, mp) > 0);
  se.exists = true;
  se.tangent = false;
  se.tie = near ? tie_level::near : tie_level::none;
  for (int d = 0; d < 2; ++d) {
    se.s[d] = mp[d] + mm[d];
    se.w[d] = mp[d] - mm[d];
  }
  se.d = 1;
  se.boundary3 = {minus_dir, plus_dir};
}

}  // namespace concur::detail
