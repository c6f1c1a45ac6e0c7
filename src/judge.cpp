// judge(): one prepared grasp through every step, and the tie levels of the
// verdicts.
#include "concur/judge.hpp"

#include <algorithm>
#include <utility>

#include "judgment.hpp"

namespace concur {

namespace detail {

judgment::judgment(const grasp& g, const judge_settings& settings) : pr(g) {
  const prepared& p = pr;
  judge_result& r = result;
  r.sectors = sectors_of(p);
  tie_level sector_tie = tie_level::none;
  for (int i = 0; i < 3; ++i) sector_tie = worst(sector_tie, p.sector(i).tie);
  r.criterion = criterion_of(p);
  // The decisive signs: every permutation's when the verdict is true, the
  // most robust failing permutation's when it is false.
  tie_level crit_tie = r.criterion.verdict ? tie_level::none : tie_level::exact;
  for (const auto& perm : r.criterion.permutations) {
    if (r.criterion.verdict) crit_tie = worst(crit_tie, perm.tie);
    else if (!perm.satisfied) crit_tie = std::min(crit_tie, perm.tie);
  }
  if (r.criterion.permutations.empty()) crit_tie = tie_level::none;
  r.ties.criterion = worst(sector_tie, crit_tie);
  regions = regions_of(p);
  r.polygons = polygons_of(p, r.criterion, regions, settings.boolean_polygon);
  r.ties.polygon = worst(sector_tie, r.polygons.concurrent_tie);
  bool cone_is_zero = false;
  r.forces = force_closure_of(p, &cone_is_zero);
  // When the internal-force cone is {0}, the verdict's tie level also counts
  // the signs of the equilibrium polygon (T ∩ triangle), whose degeneracy is
  // that of the cone (a point of it at an apex, on an edge): as judge() has
  // reported since the first release.
  const tie_level equilibrium_tie = cone_is_zero ? regions.equilibrium.tie : tie_level::none;
  r.ties.force_closure = worst(sector_tie, worst(r.forces.decision_tie, equilibrium_tie));
  r.exact_fallbacks = p.signs().fallbacks();
  const detail::sign_stage_counts& c = p.signs().stage_counts();
  r.stages = {c.filter, c.interval, c.double_word, c.mp_interval, c.exact};
}

}  // namespace detail

judge_result judge(const grasp& g, const judge_settings& settings) {
  return std::move(detail::judgment(g, settings).result);
}

}  // namespace concur
