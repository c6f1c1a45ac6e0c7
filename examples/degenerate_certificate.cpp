// Certifies a degenerate boundary case that float code cannot decide: a
// crossing of two sector boundaries that lies exactly on the boundary of the
// third sector, and a sector that is exactly tangent to the contact plane.
#include <concur/judge.hpp>

#include <cstdio>

int main() {
  using concur::rational;
  // Plane z = 0, mu = 1: every sector is a right angle around its in-plane
  // normal.  S1 = {x >= 0, y >= 0} at (0,0); S2 = {x <= 4, y >= 0} at (4,0);
  // S3 at (2,2) opens downwards, and its boundary rays along (-1,-1) and (1,-1)
  // pass exactly through C1 and C2.  The boundary rays of S1 and S2 overlap
  // along the edge C1C2, so P_12 = {C1, C2}: both exactly on the boundary of S3.
  auto c = [](rational x, rational y, rational nx, rational ny) {
    return concur::contact{{x, y, 0}, {nx, ny, 0}, std::nullopt};
  };
  const concur::grasp boundary({c(0, 0, 1, 1), c(4, 0, -1, 1), c(2, 2, 0, -1)}, rational(1));
  const auto r = concur::judge(boundary);
  std::printf("apex C3 at (2,2): its sector's boundary rays go through C1 and C2 exactly.\n");
  for (const auto& p : r.criterion.permutations)
    std::printf("  (%d,%d,%d): inside %d, boundary %d, outside %d -> %s\n", p.i, p.j, p.k, p.inside, p.boundary,
                p.outside, p.satisfied ? "satisfied" : "not satisfied");
  std::printf("  verdict: %s (exact fallbacks used: %d)\n", r.criterion.verdict ? "TRUE" : "FALSE",
              r.exact_fallbacks);

  // Tangent: plane z = 0, normal (4, 0, 3), mu = 3/4 gives D = 0 exactly.
  const concur::grasp tangent({concur::contact{{0, 0, 0}, {4, 0, 3}, std::nullopt}, c(1, 0, -1, 0), c(0, 1, 0, -1)},
                              rational(3, 4));
  const auto t = concur::judge(tangent);
  std::printf("normal (4,0,3), mu = 3/4: sector 1 %s, tangent %s (delta ~ %.15f deg = atan(3/4))\n",
              t.sectors[0].exists ? "exists" : "does not exist", t.sectors[0].tangent ? "yes" : "no",
              t.sectors[0].delta_deg);
  return 0;
}
