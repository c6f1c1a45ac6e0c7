// The critical friction coefficient's search: the event polynomials in
// u = mu^2, their real roots, and the exact judge on the gaps between them
// (docs/critical-friction.md); critical_value.cpp describes the root found.
#include "concur/critical_friction.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "concur/judge.hpp"
#include "critical_events.hpp"
#include "critical_value.hpp"
#include "exact/polynomial.hpp"
#include "exact/roots.hpp"
#include "halfplane.hpp"
#include "internal.hpp"

namespace concur {
namespace detail {
using namespace poly;
namespace {

/// The rational parameter whose square lies strictly between the roots a and
/// b (b null: above a; a null: between 0 and b), the simplest one.
mpq_class sample_between(const real_root* a, const real_root* b) {
  real_root x = a ? *a : real_root{}, y = b ? *b : real_root{};
  if (a && b)
    while (!(x.upper < y.lower)) {  // separate the intervals (distinct roots)
      if (x.upper - x.lower >= y.upper - y.lower) bisect(x);
      else bisect(y);
    }
  const mpq_class low = a ? x.upper : mpq_class(0);  // a <= low
  for (unsigned bits = 8;; bits *= 2) {
    // lam with low < lam^2 < high.
    mpq_class lam_low = sqrt_bounds(low, bits).second;  // lam_low^2 >= low
    if (!b) {
      mpz_class c;
      mpz_cdiv_q(c.get_mpz_t(), lam_low.get_num_mpz_t(), lam_low.get_den_mpz_t());
      mpq_class lam(c);
      if (lam * lam <= low) lam += 1;
      return lam;
    }
    const mpq_class lam_high = sqrt_bounds(y.lower, bits).first;  // lam_high^2 <= b.lower
    if (lam_high > 0 && lam_low == 0) lam_low = lam_high / 2;        // no root below: (0, b)
    if (lam_low < lam_high) {
      mpq_class lam = simplest_between(lam_low, lam_high);
      if (lam * lam > low && lam * lam < y.lower) return lam;
    }
    if (bits > 1u << 16) throw std::logic_error("critical_mu: no rational between two critical values");
  }
}

/// The grasp at parameter lam: mu = lam, or every coefficient times lam.
grasp at_parameter(const grasp& g, friction_parameter parameter, const mpq_class& lam) {
  std::array<contact, 3> contacts = g.contacts();
  if (parameter == friction_parameter::scale) {
    for (int i = 0; i < 3; ++i) contacts[static_cast<std::size_t>(i)].friction_coefficient = lam * g.friction_coefficient(i);
    return grasp(contacts, lam * g.friction_coefficient());
  }
  return grasp(contacts, lam);
}

bool polygon_is_2d(const grasp& g) {
  const prepared pr(g);
  if (!pr.all_sectors_exist()) return false;
  return intersect(pr, sector_lines(), true).kind == polygon_kind::polygon;
}

struct candidate_set {
  std::vector<real_root> roots;
  grasp_events events;
};

/// The index (into set.roots) of the first candidate after which `holds` is
/// true (bisection: holds is monotone), or none: never.
template <class Holds>
std::optional<std::size_t> first_true(const grasp& g, friction_parameter parameter, const candidate_set& set,
                                      const std::vector<std::size_t>& candidates, Holds&& holds, int& judgments) {
  if (candidates.empty()) return std::nullopt;
  // gap k is (c_k, c_{k+1}); the last is (c_last, inf).  Find the first true.
  auto gap_holds = [&](std::size_t k) {
    const real_root* a = &set.roots[candidates[k]];
    const real_root* b = k + 1 < candidates.size() ? &set.roots[candidates[k + 1]] : nullptr;
    ++judgments;
    return holds(at_parameter(g, parameter, sample_between(a, b)));
  };
  std::size_t lo = 0, hi = candidates.size();  // answer in [lo, hi]; hi = none
  if (!gap_holds(candidates.size() - 1)) return std::nullopt;
  hi = candidates.size() - 1;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (gap_holds(mid)) hi = mid;
    else lo = mid + 1;
  }
  return candidates[lo];
}

void add_events(critical_value& v, const real_root& root, const grasp_events& events,
                const std::vector<friction_event>& allowed) {
  std::vector<int> sources = root.sources;
  std::sort(sources.begin(), sources.end());  // in the order of the sources: appearances, pinches, ...
  // The boundaries are named at v's (refined) description of the value.
  const real_root at{v.polynomial, v.lower, v.upper, v.rational_value.has_value(), {}};
  for (int s : sources) {
    const event_source& e = events.sources[static_cast<std::size_t>(s)];
    if (std::find(allowed.begin(), allowed.end(), e.kind) != allowed.end())
      v.events.push_back({e.kind, e.contacts, name_boundaries(e, v.infinite ? root : at, events)});
  }
}

candidate_set candidates_of(const grasp& g, const std::array<mpq_class, 3>& m, const mpq_class* at_least,
                            bool parallel = true) {
  candidate_set set;
  set.events = events_of(g, m, parallel);
  if (set.events.some_sector_never) return set;
  std::vector<int_polynomial> polys;
  for (std::size_t k = 0; k < set.events.sources.size(); ++k) polys.push_back(polynomial_of(set.events, k));
  set.roots = real_roots(polys, at_least ? *at_least : set.events.threshold);
  return set;
}

std::vector<std::size_t> candidates_for(const candidate_set& set, const std::vector<friction_event>& allowed) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < set.roots.size(); ++k)
    for (int s : set.roots[k].sources)
      if (std::find(allowed.begin(), allowed.end(), set.events.sources[static_cast<std::size_t>(s)].kind) !=
          allowed.end()) {
        out.push_back(k);
        break;
      }
  return out;
}

const std::vector<friction_event> force_closure_events = {friction_event::sector_appears, friction_event::pinch,
                                                          friction_event::concurrent};
const std::vector<friction_event> all_events = {friction_event::sector_appears, friction_event::pinch,
                                                friction_event::concurrent, friction_event::parallel};

/// The critical value for the events of `allowed` and the monotone verdict
/// `holds`.  First only the rational events: the exact judge on the gaps
/// between them brackets the value, and when Descartes' rule shows that no
/// other event polynomial has a root in the bracket, the rational event in it
/// is the value (or, above every rational event, infinity).  Otherwise every
/// candidate is isolated (`full`, CGAL's algebraic kernel) and the gaps
/// between them are judged.
template <class Holds, class Full>
critical_value critical_value_for(const grasp& g, friction_parameter parameter, const grasp_events& ev,
                                  const std::vector<friction_event>& allowed, Holds&& holds, Full&& full,
                                  int& judgments) {
  auto is_allowed = [&](const event_source& e) {
    return std::find(allowed.begin(), allowed.end(), e.kind) != allowed.end();
  };
  std::vector<real_root> rationals;
  std::vector<const int_polynomial*> others;
  std::vector<int> other_sources;
  std::optional<std::size_t> concurrency;  // its source, while its polynomial waits
  for (std::size_t k = 0; k < ev.sources.size(); ++k) {
    const event_source& e = ev.sources[k];
    if (!is_allowed(e)) continue;
    if (e.pending) {
      concurrency = k;
      continue;
    }
    if (e.polynomial.size() < 2) continue;
    if (e.polynomial.size() > 2) {
      others.push_back(&e.polynomial);
      other_sources.push_back(static_cast<int>(k));
      continue;
    }
    mpq_class v(-e.polynomial[0], e.polynomial[1]);
    v.canonicalize();
    if (v < ev.threshold) continue;
    rationals.push_back({{-v.get_num(), v.get_den()}, v, v, true, {static_cast<int>(k)}});
  }
  std::sort(rationals.begin(), rationals.end(), [](const real_root& a, const real_root& b) { return a.lower < b.lower; });
  std::vector<real_root> merged;
  for (real_root& r : rationals) {
    if (!merged.empty() && merged.back().lower == r.lower) merged.back().sources.push_back(r.sources[0]);
    else merged.push_back(std::move(r));
  }
  if (!merged.empty()) {
    // Gap k: (merged[k], merged[k + 1]), the last to infinity.
    std::vector<std::optional<mpq_class>> sample(merged.size());
    auto gap_holds = [&](std::size_t k) {
      const real_root* b = k + 1 < merged.size() ? &merged[k + 1] : nullptr;
      sample[k] = sample_between(&merged[k], b);
      ++judgments;
      return holds(at_parameter(g, parameter, *sample[k]));
    };
    std::size_t lo = 0, hi = merged.size();  // the first true gap is in [lo, hi); hi: none
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (gap_holds(mid)) hi = mid;
      else lo = mid + 1;
    }
    const std::size_t first = lo;
    auto square = [](const mpq_class& x) { return mpq_class(x * x); };
    // The bracket: the value lies in [low, high); `holds` is false at low
    // (or low is the lowest candidate itself) and true at high.
    std::optional<mpq_class> low, high;
    std::optional<real_root> inside;  // the one rational candidate in [low, high), if any
    bool low_is_candidate = false;
    if (first < merged.size()) {
      if (first > 0 && !sample[first - 1])  // false by monotonicity: only a bracket end
        sample[first - 1] = sample_between(&merged[first - 1], &merged[first]);
      low = first == 0 ? merged[0].lower : square(*sample[first - 1]);
      low_is_candidate = first == 0;
      high = square(*sample[first]);
      inside = merged[first];
    } else if (!others.empty() || concurrency) {
      // Not above every rational event: infinity unless another event
      // polynomial has a root above, where `holds` then becomes true.
      if (concurrency) {
        const int_polynomial& P = polynomial_of(ev, *concurrency);
        if (P.size() >= 2) {
          others.push_back(&P);
          other_sources.push_back(static_cast<int>(*concurrency));
        }
        concurrency.reset();
      }
      if (!sample.back()) sample.back() = sample_between(&merged.back(), nullptr);
      low = square(*sample.back());
      mpq_class bound = *low + 1;
      for (const int_polynomial* p : others) bound = std::max(bound, root_bound(*p));
      mpq_class lam = sqrt_bounds(bound, 8).second;
      if (lam * lam <= bound) lam += 1;
      ++judgments;
      if (!holds(at_parameter(g, parameter, lam))) return infinite_value();  // above every candidate: never
      high = lam * lam;
    } else {
      return infinite_value();
    }
    // Most often the rational event inside is the value: the judge just
    // above it (and just below, unless it is the bracket's end) shrinks the
    // bracket to a relative 2^-24 around it in one or two judgments.
    if (inside) {
      const mpq_class& r = inside->lower;
      auto probe = [&](const mpq_class& u_target, bool above) {
        // A rational lambda with lambda^2 on the given side of r, within the bracket.
        const mpq_class lam = above ? sqrt_bounds(u_target, 40).second : sqrt_bounds(u_target, 40).first;
        const mpq_class u = lam * lam;
        if (!(*low < u && u < *high) || (above ? !(u > r) : !(u < r))) return;
        ++judgments;
        if (holds(at_parameter(g, parameter, lam))) {
          high = u;
        } else {
          low = u;
          low_is_candidate = false;
        }
      };
      const mpq_class eps = r / mpq_class(mpz_class(1) << 24);
      if (r > 0) {
        probe(r + eps, true);
        if (!low_is_candidate && *high <= r + 2 * eps) probe(r - eps, false);
      }
      if (!(*low <= r && r < *high)) inside.reset();
    }
    // Narrow the bracket (exact judge at rationals inside it) until Descartes'
    // rule shows what it holds: only the rational candidate, or one simple
    // root of one event polynomial and no rational candidate.
    for (int round = 0; round < 24; ++round) {
      // Concurrency is ruled out of the bracket by interval arithmetic, or
      // (after a few narrowings, or when no rational event is inside) its
      // polynomial joins the others.
      bool clear = !concurrency || (inside && concurrency_excluded(ev, *low, *high));
      // Narrowing helps only when no concurrency sits on the rational event
      // itself (exactly degenerate grasps): tested there first.
      const bool hopeless = !clear && inside && round == 0 && !concurrency_excluded(ev, inside->lower, inside->lower);
      if (!clear && (!inside || round >= 6 || hopeless)) {
        const int_polynomial& P = polynomial_of(ev, *concurrency);
        if (P.size() >= 2) {
          others.push_back(&P);
          other_sources.push_back(static_cast<int>(*concurrency));
        }
        concurrency.reset();
        clear = true;
      }
      int total = 0, which = -1;
      bool root_at_low = false;
      for (std::size_t k = 0; k < others.size(); ++k) {
        if (!low_is_candidate && sign_at(*others[k], *low) == 0) root_at_low = true;
        const int v = sign_variations(*others[k], *low, *high);
        total += v;
        if (v > 0) which = static_cast<int>(k);
      }
      if (root_at_low) break;  // a candidate on the bracket's end: the full isolation decides
      if (clear && total == 0 && inside) {
        real_root& r = *inside;
        for (std::size_t k = 0; k < others.size(); ++k)  // a polynomial vanishing at the value itself
          if (sign_at(*others[k], r.lower) == 0) r.sources.push_back(other_sources[k]);
        critical_value v = describe(r);
        add_events(v, r, ev, allowed);
        return v;
      }
      if (clear && total == 1 && !inside) {
        // Exactly one root in (low, high), a simple one, of polynomial `which`.
        real_root r{squarefree(*others[static_cast<std::size_t>(which)]), *low, *high, false,
                    {other_sources[static_cast<std::size_t>(which)]}};
        critical_value v = describe(r);
        add_events(v, r, ev, allowed);
        return v;
      }
      if (clear && total == 0 && !inside) break;  // nothing in the bracket: cannot be; the full isolation decides
      // Split at a rational parameter whose square lies inside.
      const mpq_class a = sqrt_bounds(*low, 64).second, b = sqrt_bounds(*high, 64).first;
      if (!(a < b)) break;
      const mpq_class lam = simplest_between(a + (b - a) / 4, b - (b - a) / 4);  // near the middle, short
      ++judgments;
      if (holds(at_parameter(g, parameter, lam))) {
        high = lam * lam;
      } else {
        low = lam * lam;
        low_is_candidate = false;
      }
      if (inside && !(*low <= inside->lower && inside->lower < *high)) inside.reset();
    }
  }
  const candidate_set& set = full();
  const std::vector<std::size_t> candidates = candidates_for(set, allowed);
  const std::optional<std::size_t> root = first_true(g, parameter, set, candidates, holds, judgments);
  if (!root) return infinite_value();
  critical_value v = describe(set.roots[*root]);
  add_events(v, set.roots[*root], set.events, allowed);
  return v;
}

profile_verdicts verdicts_at(const grasp& g) {
  const judge_result r = judge(g, judge_settings{false});
  return {r.criterion.verdict, r.polygons.concurrent.kind, r.polygons.concurrent.bounded, r.forces.force_closure};
}

bool operator==(const profile_verdicts& a, const profile_verdicts& b) {
  return a.criterion == b.criterion && a.kind == b.kind && a.bounded == b.bounded && a.force_closure == b.force_closure;
}

}  // namespace
}  // namespace detail

critical_friction critical_mu(const grasp& g, const critical_options& options) {
  using namespace detail;
  critical_friction out;
  const std::array<mpq_class, 3> m = directions(g, out.parameter);
  const grasp_events events = events_of(g, m, options.polygon);
  if (events.some_sector_never) {
    out.force_closure = infinite_value();
    out.polygon = infinite_value();
    return out;
  }
  std::optional<candidate_set> full;  // every candidate isolated, on first need
  auto full_set = [&]() -> const candidate_set& {
    if (!full) {
      full.emplace();
      full->events = events;
      std::vector<int_polynomial> polys;
      for (std::size_t k = 0; k < events.sources.size(); ++k) polys.push_back(polynomial_of(events, k));
      full->roots = real_roots(polys, events.threshold);
    }
    return *full;
  };
  out.force_closure = critical_value_for(
      g, out.parameter, events, force_closure_events,
      [](const grasp& x) { return decide_force_closure(x).force_closure; }, full_set, out.judgments);
  out.polygon = options.polygon ? critical_value_for(g, out.parameter, events, all_events, polygon_is_2d, full_set,
                                                     out.judgments)
                                : infinite_value();
  return out;
}

friction_profile profile(const grasp& g) {
  using namespace detail;
  friction_profile out;
  const std::array<mpq_class, 3> m = directions(g, out.parameter);
  const mpq_class zero(0);
  const candidate_set set = candidates_of(g, m, &zero);
  critical_value origin;
  origin.polynomial = {0, 1};
  origin.lower = origin.upper = 0;
  origin.rational_value = mpq_class(0);
  origin.mu = mpq_class(0);
  origin.approx = 0;
  // Candidates in (0, inf); 0 itself starts the profile.
  std::vector<std::size_t> candidates;
  for (std::size_t k = 0; k < set.roots.size(); ++k)
    if (!(set.roots[k].rational && set.roots[k].lower == 0)) candidates.push_back(k);
  struct raw_piece {
    const real_root* from;  // null: 0
    mpq_class sample;
    profile_verdicts v;
  };
  std::vector<raw_piece> raw;
  const real_root* previous = nullptr;
  for (std::size_t k = 0; k <= candidates.size(); ++k) {
    const real_root* next = k < candidates.size() ? &set.roots[candidates[k]] : nullptr;
    const mpq_class lam = sample_between(previous, next);
    raw.push_back({previous, lam, verdicts_at(at_parameter(g, out.parameter, lam))});
    previous = next;
  }
  auto value_of = [&](const real_root* r) {
    if (!r) return origin;
    critical_value v = describe(*r);
    add_events(v, *r, set.events, all_events);
    return v;
  };
  out.breakpoints.push_back({origin, std::nullopt});  // mu = 0: no sector, nothing to judge
  for (std::size_t k = 0; k < raw.size(); ++k) {
    if (k > 0) {
      critical_value at = value_of(raw[k].from);
      std::optional<profile_verdicts> here;  // judged when mu there is rational
      if (at.mu) here = verdicts_at(at_parameter(g, out.parameter, *at.mu));
      const bool change = !(raw[k].v == raw[k - 1].v) || (here && !(*here == raw[k].v));
      if (!change) continue;  // nothing changes here: merged
      out.breakpoints.push_back({std::move(at), here});
    }
    profile_piece piece;
    piece.from = out.breakpoints.back().at;
    piece.sample = raw[k].sample;
    piece.verdicts = raw[k].v;
    out.pieces.push_back(piece);
  }
  for (std::size_t k = 0; k < out.pieces.size(); ++k)
    out.pieces[k].to = k + 1 < out.breakpoints.size() ? out.breakpoints[k + 1].at : infinite_value();
  return out;
}

}  // namespace concur
