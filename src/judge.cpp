#include "concur/judge.hpp"

#include "internal.hpp"
#include "polygon_detail.hpp"

namespace concur {

judge_result judge(const grasp& g) {
  const detail::prepared p(g);
  judge_result r;
  r.sectors = detail::sectors_of(p);
  r.criterion = detail::criterion_of(p);
  r.polygons = detail::polygons_of(p, r.criterion);
  r.forces = detail::force_closure_of(p, g);
  r.exact_fallbacks = p.fallbacks();
  return r;
}

}  // namespace concur
