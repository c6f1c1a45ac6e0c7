#include "concur/judge.hpp"

#include <algorithm>

#include "internal.hpp"
#include "polygon_detail.hpp"

namespace concur {

judge_result judge(const grasp& g) {
  const detail::prepared p(g);
  judge_result r;
  r.sectors = detail::sectors_of(p);
  int sector_tie = 0;
  for (int i = 0; i < 3; ++i) sector_tie = std::max(sector_tie, p.sector(i).tie);
  p.take_tie();
  r.criterion = detail::criterion_of(p);
  r.ties.criterion = std::max(sector_tie, p.take_tie());
  r.polygons = detail::polygons_of(p, r.criterion);
  r.ties.polygon = std::max(sector_tie, r.polygons.concurrent_tie);
  r.forces = detail::force_closure_of(p, g);
  r.ties.force_closure = std::max(sector_tie, r.forces.decision_tie);
  r.exact_fallbacks = p.fallbacks();
  return r;
}

}  // namespace concur
