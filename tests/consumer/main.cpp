// Judges the tangent and the 3-4-5 grasps through the installed library.
#include <concur/judge.hpp>

#include <cstdio>

int main() {
  using concur::contact;
  using concur::rational;
  auto c = [](long x, long y, long nx, long ny) { return contact{{x, y, 0}, {nx, ny, 0}, std::nullopt}; };
  const concur::grasp tangent({contact{{0, 0, 0}, {4, 0, 3}, std::nullopt}, c(1, 0, -1, 0), c(0, 1, 0, -1)},
                              rational(3, 4));
  const concur::grasp triangle({c(0, 0, 2, 1), c(6, 0, -2, 1), contact{{3, 4, 0}, {0, -1, 0}, rational(3, 4)}},
                               rational(1, 2));
  const auto t = concur::judge(tangent);
  const auto j = concur::judge(triangle);
  const bool ok = t.sectors[0].tangent && !t.forces.force_closure && j.criterion.verdict && j.exists() &&
                  j.criterion.permutations[0].boundary == 3;
  std::printf("consumer: tangent %d, 3-4-5 verdict %d, exists %d -> %s\n", t.sectors[0].tangent, j.criterion.verdict,
              j.exists(), ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
