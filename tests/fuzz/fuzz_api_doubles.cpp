// libFuzzer harness: the C++ API on arbitrary doubles (subnormals, +-0,
// 1e+-308, NaN, Inf, huge and tiny mixed).  Bad input must throw
// std::invalid_argument; good input must be judged with consistent results.
#include <concur/draw.hpp>
#include <concur/judge.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  double v[19] = {0};
  std::memcpy(v, data, std::min(size, sizeof v));
  double p[3][3], n[3][3];
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) {
      p[i][d] = v[3 * i + d];
      n[i][d] = v[9 + 3 * i + d];
    }
  try {
    const concur::grasp g = concur::make_grasp(p, n, std::fabs(v[18]));
    const concur::judge_result r = concur::judge(g);
    // Invariants that must hold on every judged grasp.
    if (r.criterion.verdict && !r.exists()) std::abort();  // soundness
    if (r.polygons.equilibrium.kind == concur::polygon_kind::polygon && !r.forces.force_closure) std::abort();
    if (r.forces.force_closure != r.forces.witness.has_value()) std::abort();
    for (const auto& s : r.sectors)
      if (s.exists && s.tangent) std::abort();
    if (size % 2 == 1) {  // the picture too: same verdicts, no NaN or Inf written
      const concur::picture pic = concur::draw(g);
      if (pic.judgment.exists() != r.exists() || pic.judgment.forces.force_closure != r.forces.force_closure)
        std::abort();
      if (pic.svg.find("nan") != std::string::npos || pic.svg.find("inf") != std::string::npos) std::abort();
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
