// Every comparison in one binary and one run, on the same inputs:
//   random     grasps on the ellipsoid (x/3)^2 + (y/4)^2 + (z/3)^2 = 1
//   degenerate `concur generate --kind degenerate`: points exactly on boundaries,
//              tangent sectors, T a point or a segment, in random rational poses
//   near       `concur generate --kind near`: those moved by a relative 1e-14
// and every method: the float reference (the paper in doubles), the exact
// criterion alone, judge --fast (every field from the filtered exact layer),
// the default judge (criterion, Boolean polygon, force closure), the
// criterion written plainly on CGAL's sqrt kernel, and the critical friction
// coefficient exactly (critical_mu) beside the float bisection a user would
// otherwise write; and how many signs each stage of the cascade settles
// (sign_stages), and judge --fast's median by the verdict's class
// (judge_fast_classes).  Counters give per-grasp medians in microseconds.
//
//   ./build/bench/bench_judge --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <concur/criterion.hpp>
#include <concur/critical_friction.hpp>
#include <concur/float_reference.hpp>
#include <concur/generate.hpp>
#include <concur/io.hpp>
#include <concur/judge.hpp>

// The one private header: the plain CGAL criterion is a test-and-benchmark
// computation (src/cgal_reference.hpp), not part of the public API.
#include "cgal_reference.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

struct input {
  concur::grasp exact;
  concur::float_reference::grasp approx;
};

input from_doubles(const double (&p)[3][3], const double (&n)[3][3], double mu) {
  concur::float_reference::grasp f;
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) {
      f.position[i][d] = p[i][d];
      f.inward_normal[i][d] = n[i][d];
    }
  f.mu = mu;
  return {concur::make_grasp(p, n, mu), f};
}

std::vector<input> random_set(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  std::normal_distribution<double> gauss;
  std::vector<input> out;
  while (static_cast<int>(out.size()) < count) {
    double nrm[3] = {gauss(rng), gauss(rng), gauss(rng)};
    const double l = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    for (double& x : nrm) x /= l;
    const double a[3] = {std::abs(nrm[0]) < 0.9 ? 1.0 : 0.0, std::abs(nrm[0]) < 0.9 ? 0.0 : 1.0, 0};
    double u[3] = {nrm[1] * a[2] - nrm[2] * a[1], nrm[2] * a[0] - nrm[0] * a[2], nrm[0] * a[1] - nrm[1] * a[0]};
    const double ul = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (double& x : u) x /= ul;
    const double v[3] = {nrm[1] * u[2] - nrm[2] * u[1], nrm[2] * u[0] - nrm[0] * u[2], nrm[0] * u[1] - nrm[1] * u[0]};
    const double off = uni(rng) - 0.5;
    double ang[3] = {uni(rng) * 6.283185307179586, uni(rng) * 6.283185307179586, uni(rng) * 6.283185307179586};
    std::sort(ang, ang + 3);
    double p[3][3], n[3][3];
    for (int i = 0; i < 3; ++i) {
      double d[3];
      for (int t = 0; t < 3; ++t) d[t] = off * nrm[t] + std::cos(ang[i]) * u[t] + std::sin(ang[i]) * v[t];
      const double s = 1 / std::sqrt(d[0] * d[0] / 9 + d[1] * d[1] / 16 + d[2] * d[2] / 9);
      for (int t = 0; t < 3; ++t) p[i][t] = s * d[t];
      n[i][0] = -p[i][0] / 9;
      n[i][1] = -p[i][1] / 16;
      n[i][2] = -p[i][2] / 9;
    }
    try {
      out.push_back(from_doubles(p, n, 0.2 + 0.8 * uni(rng)));
    } catch (const std::invalid_argument&) {
    }
  }
  return out;
}

/// concur's own generator: exactly degenerate grasps, or those moved by a
/// relative 1e-14; the float reference sees their nearest doubles.
std::vector<input> generated_set(concur::generate_kind kind, int count) {
  std::vector<input> out;
  for (const concur::grasp& g : concur::generate(kind, static_cast<std::size_t>(count), 2)) {
    try {
      out.push_back({g, concur::to_doubles(g)});
    } catch (const std::invalid_argument&) {
    }
  }
  return out;
}

const std::vector<input>& inputs(int set) {
  static const std::vector<input> sets[3] = {random_set(1, 2000), generated_set(concur::generate_kind::degenerate, 500),
                                             generated_set(concur::generate_kind::near, 500)};
  return sets[set];
}

const char* set_name(int s) { return s == 0 ? "random" : s == 1 ? "degenerate" : "near"; }

template <class F>
void run(benchmark::State& state, F&& method) {
  const auto& in = inputs(static_cast<int>(state.range(0)));
  std::vector<double> times;
  times.reserve(in.size());
  for (auto _ : state) {
    times.clear();
    for (const input& g : in) {
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(method(g));
      const auto t1 = std::chrono::steady_clock::now();
      times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
  }
  std::nth_element(times.begin(), times.begin() + static_cast<long>(times.size() / 2), times.end());
  // Per thread, averaged over the threads of a ->Threads(n) run.
  state.counters["median_us"] = benchmark::Counter(times[times.size() / 2], benchmark::Counter::kAvgThreads);
  state.counters["grasps"] = benchmark::Counter(static_cast<double>(in.size()), benchmark::Counter::kAvgThreads);
  state.SetLabel(set_name(static_cast<int>(state.range(0))));
}

void float_reference(benchmark::State& s) {
  run(s, [](const input& g) { return concur::float_reference::judge(g.approx).verdict; });
}
void exact_criterion(benchmark::State& s) {
  run(s, [](const input& g) { return concur::evaluate_criterion(g.exact).verdict; });
}
void judge_default(benchmark::State& s) {
  run(s, [](const input& g) { return concur::judge(g.exact).exists(); });
}
void judge_fast(benchmark::State& s) {
  run(s, [](const input& g) { return concur::judge(g.exact, concur::judge_settings{false}).exists(); });
}
/// Where each stage of the sign cascade settles the signs of judge --fast on
/// each set (docs/math.md 3): totals over the set, counted, not timed.
void sign_stages(benchmark::State& state) {
  const auto& in = inputs(static_cast<int>(state.range(0)));
  concur::judge_result::sign_stages total;
  for (auto _ : state)
    for (const input& g : in) {
      const auto r = concur::judge(g.exact, concur::judge_settings{false});
      total.filter += r.stages.filter;
      total.interval += r.stages.interval;
      total.double_word += r.stages.double_word;
      total.mp_interval += r.stages.mp_interval;
      total.exact += r.stages.exact;
    }
  state.counters["filter"] = total.filter;
  state.counters["interval"] = total.interval;
  state.counters["double_word"] = total.double_word;
  state.counters["mpfr"] = total.mp_interval;
  state.counters["exact"] = total.exact;
  state.SetLabel(set_name(static_cast<int>(state.range(0))));
}
/// judge --fast's per-grasp median by the verdict's class (no polygon; a
/// polygon without force closure; with it; a point or a segment), with
/// each class's share of the set: which class the set's median falls in.
void judge_fast_classes(benchmark::State& state) {
  const auto& in = inputs(static_cast<int>(state.range(0)));
  std::array<std::vector<double>, 4> times;
  for (auto _ : state) {
    for (auto& t : times) t.clear();
    for (const input& g : in) {
      const auto t0 = std::chrono::steady_clock::now();
      const concur::judge_result r = concur::judge(g.exact, concur::judge_settings{false});
      const auto t1 = std::chrono::steady_clock::now();
      const std::size_t c = r.polygons.concurrent.kind == concur::polygon_kind::empty ? 0
                            : !r.exists()                                             ? 3
                            : r.forces.force_closure                                  ? 2
                                                                                      : 1;
      times[c].push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
  }
  static const char* const names[4] = {"empty", "polygon", "polygon_fc", "point_or_segment"};
  for (std::size_t c = 0; c < 4; ++c) {
    std::vector<double>& t = times[c];
    const std::string n = names[c];
    state.counters[n + "_share"] = static_cast<double>(t.size()) / static_cast<double>(in.size());
    if (t.empty()) continue;
    std::nth_element(t.begin(), t.begin() + static_cast<long>(t.size() / 2), t.end());
    state.counters[n + "_us"] = t[t.size() / 2];
  }
  state.SetLabel(set_name(static_cast<int>(state.range(0))));
}
/// The "plain CGAL" peer: the criterion written straight on CGAL's sqrt kernel
/// (Simple_cartesian<CORE::Expr>): Ray_2 intersections and orientation tests.
void plain_cgal_criterion(benchmark::State& s) {
  run(s, [](const input& g) {
    const concur::detail::prepared p(g.exact);
    return p.all_sectors_exist() ? concur::detail::cgal_criterion_counts(p)[0][0] : 0;
  });
}

/// mu* and mu_T* exactly (judge --critical-mu's object without the JSON).
void critical_mu(benchmark::State& s) {
  run(s, [](const input& g) { return concur::critical_mu(g.exact).force_closure.approx; });
}
/// mu* alone (critical_options::polygon = false).
void critical_mu_force_closure(benchmark::State& s) {
  run(s, [](const input& g) { return concur::critical_mu(g.exact, {false}).force_closure.approx; });
}
/// What a user would otherwise write: the float force-closure test bisected
/// on mu to 1e-9 relative, from a bracket found by doubling from 1 (at most
/// 2^20; beyond, "never").  Counts its float judgments per grasp too.
double float_bisection_mu(const concur::float_reference::grasp& g, int& calls) {
  auto fc = [&](double mu) {
    concur::float_reference::grasp h = g;
    h.mu = mu;
    ++calls;
    return concur::float_reference::judge(h).force_closure;
  };
  double lo = 0, hi = 1;
  while (!fc(hi)) {
    lo = hi;
    hi *= 2;
    if (hi > 1048576) return HUGE_VAL;
  }
  while (hi - lo > 1e-9 * hi) {
    const double mid = 0.5 * (lo + hi);
    (fc(mid) ? hi : lo) = mid;
  }
  return hi;
}
void float_bisection(benchmark::State& s) {
  const auto& in = inputs(static_cast<int>(s.range(0)));
  long calls = 0;
  run(s, [&](const input& g) {
    int c = 0;
    const double mu = float_bisection_mu(g.approx, c);
    calls += c;
    return mu;
  });
  s.counters["float_calls"] = static_cast<double>(calls) / static_cast<double>(in.size() * s.iterations());
}

}  // namespace

BENCHMARK(float_reference)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(exact_criterion)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(judge_fast)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(judge_default)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(float_bisection)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(critical_mu_force_closure)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(critical_mu)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
// Two threads judging in memory at once (no JSON, no stream): each thread's
// per-grasp median against the one-thread rows above.
BENCHMARK(float_reference)->Arg(0)->Threads(2)->Unit(benchmark::kMillisecond);
BENCHMARK(judge_fast)->Arg(0)->Threads(2)->Unit(benchmark::kMillisecond);
BENCHMARK(plain_cgal_criterion)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(sign_stages)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(judge_fast_classes)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
// The Python comparison (bench/bench_python.py): the grasps of a raw
// float64 file of N x 19 numbers (positions 3x3, normals 3x3, mu) named by
// CONCUR_BENCH_ARRAYS, each made from its doubles and judged with the fast
// path, as concur.judge_batch(fast=True) does: the mean per grasp.
void arrays_fast(benchmark::State& state) {
  static const std::vector<double> data = [] {
    std::vector<double> d;
    const char* path = std::getenv("CONCUR_BENCH_ARRAYS");
    if (!path) return d;
    std::FILE* f = std::fopen(path, "rb");
    if (!f) return d;
    double x;
    while (std::fread(&x, sizeof x, 1, f) == 1) d.push_back(x);
    std::fclose(f);
    return d;
  }();
  const std::size_t n = data.size() / 19;
  if (n == 0) {
    state.SkipWithError("CONCUR_BENCH_ARRAYS names no file of N x 19 doubles");
    return;
  }
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t r = 0; r < n; ++r) {
      const double* row = data.data() + 19 * r;
      benchmark::DoNotOptimize(
          concur::judge(concur::make_grasp_strided(row, row + 9, 3, 1, row[18]), concur::judge_settings{false}).exists());
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["mean_us"] = seconds * 1e6 / (static_cast<double>(n) * static_cast<double>(state.iterations()));
  state.counters["grasps"] = static_cast<double>(n);
}
BENCHMARK(arrays_fast)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
