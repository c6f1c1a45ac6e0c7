#include "concur/judge.hpp"

#include <algorithm>

#include "internal.hpp"
#include "polygon_detail.hpp"

namespace concur {

judge_result judge(const grasp& g, const judge_settings& settings) {
  const detail::prepared p(g);
  judge_result r;
  r.sectors = detail::sectors_of(p);
  int sector_tie = 0;
  for (int i = 0; i < 3; ++i) sector_tie = std::max(sector_tie, p.sector(i).tie);
  p.take_tie();
  r.criterion = detail::criterion_of(p);
  // The decisive signs: every permutation's when the verdict is true, the
  // most robust failing permutation's when it is false.
  int crit_tie = r.criterion.verdict ? 0 : 2;
  for (const auto& perm : r.criterion.permutations)
    crit_tie = r.criterion.verdict ? std::max(crit_tie, perm.tie) : perm.satisfied ? crit_tie : std::min(crit_tie, perm.tie);
  if (r.criterion.permutations.empty()) crit_tie = 0;
  r.ties.criterion = std::max(sector_tie, crit_tie);
  r.polygons = detail::polygons_of(p, r.criterion, settings.boolean_polygon);
  r.ties.polygon = std::max(sector_tie, r.polygons.concurrent_tie);
  r.forces = detail::force_closure_of(p, g);
  r.ties.force_closure = std::max(sector_tie, r.forces.decision_tie);
  r.exact_fallbacks = p.fallbacks();
  return r;
}

}  // namespace concur
