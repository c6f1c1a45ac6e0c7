#include "concur/criterion.hpp"

#include "internal.hpp"

namespace concur {
namespace detail {
namespace {

location from_signs(int s_minus, int s_plus) {
  if (s_minus > 0 && s_plus > 0) return location::inside;
  if (s_minus >= 0 && s_plus >= 0) return location::boundary;
  return location::outside;
}

/// Does apex r_p lie on the closed ray from r_q along d_q(sd)?  (p != q)
bool apex_on_ray(const prepared& pr, int p, int q, int sd) {
  const frame<filtered>& ff = pr.filter_frame();
  if (pr.sign(cross(ff.dir[q][sd], ff.apex[p] - ff.apex[q]),
              [&](const auto& f) { return cross(f.dir[q][sd], f.apex[p] - f.apex[q]); }) != 0)
    return false;
  return pr.sign([&](const auto& f) { return dot(f.dir[q][sd], f.apex[p] - f.apex[q]); }) > 0;
}

}  // namespace

location locate_apex(const prepared& pr, int p, int k) {
  const int sm = pr.sign([&](const auto& f) { return cross(f.dir[k][minus], f.apex[p] - f.apex[k]); });
  const int sp = pr.sign([&](const auto& f) { return cross(f.apex[p] - f.apex[k], f.dir[k][plus]); });
  return from_signs(sm, sp);
}

criterion_result criterion_of(const prepared& pr) {
  criterion_result out;
  if (!pr.all_sectors_exist()) {
    out.failed_step = 1;
    return out;
  }
  out.verdict = true;
  out.permutations.reserve(3);
  const prepared::upward_scope upward(pr);  // every sign below; no approximations
  pr.take_tie();
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    permutation_result perm;
    perm.i = i + 1;
    perm.j = j + 1;
    perm.k = k + 1;
    perm.points.reserve(6);
    // Two distinct ray pairs meet at the same point only at an apex (rays from one
    // apex along d- and d+ share nothing else), so P_ij is: the apexes lying on the
    // other sector's rays (this covers collinear overlaps, whose endpoints are such
    // apexes), plus the crossings at positive parameters on both rays.
    if (apex_on_ray(pr, i, j, minus) || apex_on_ray(pr, i, j, plus))
      perm.points.push_back({pair_point::origin::apex_i, 0, 0, locate_apex(pr, i, k)});
    if (apex_on_ray(pr, j, i, minus) || apex_on_ray(pr, j, i, plus))
      perm.points.push_back({pair_point::origin::apex_j, 0, 0, locate_apex(pr, j, k)});
    // The filter's shared subexpressions, once per permutation and crossing
    // (each sign falls back to its own full expression when they do not decide).
    const frame<filtered>& ff = pr.filter_frame();
    const vec2<filtered> e = ff.apex[j] - ff.apex[i], rik = ff.apex[i] - ff.apex[k];
    const filtered cm = cross(ff.dir[k][minus], rik), cp = cross(rik, ff.dir[k][plus]);
    for (int x = 0; x < 2; ++x) {
      for (int y = 0; y < 2; ++y) {
        const vec2<filtered>&a_f = ff.dir[i][x], &b_f = ff.dir[j][y];
        const filtered ab = cross(a_f, b_f), eb = cross(e, b_f);
        const int sd = pr.sign(ab, [&](const auto& f) { return cross(f.dir[i][x], f.dir[j][y]); });
        if (sd == 0) continue;  // parallel: no crossing, collinear overlaps handled above
        // r_i + t a = r_j + u b with t = cross(e, b) / den, u = cross(e, a) / den, e = r_j - r_i.
        const int st = pr.sign(eb, [&](const auto& f) { return cross(f.apex[j] - f.apex[i], f.dir[j][y]); });
        if (st != sd) continue;  // t <= 0: t = 0 is apex r_i, counted above
        const int su = pr.sign(cross(e, a_f), [&](const auto& f) { return cross(f.apex[j] - f.apex[i], f.dir[i][x]); });
        if (su != sd) continue;
        // den * cross(d_k-, p - r_k) = den * cross(d_k-, r_i - r_k) + N cross(d_k-, a), N = cross(e, b).
        const int sm = sd * pr.sign(ab * cm + eb * cross(ff.dir[k][minus], a_f), [&](const auto& f) {
          const auto& a = f.dir[i][x];
          const auto& b = f.dir[j][y];
          const auto& dm = f.dir[k][minus];
          return cross(a, b) * cross(dm, f.apex[i] - f.apex[k]) + cross(f.apex[j] - f.apex[i], b) * cross(dm, a);
        });
        const int sp = sd * pr.sign(ab * cp + eb * cross(a_f, ff.dir[k][plus]), [&](const auto& f) {
          const auto& a = f.dir[i][x];
          const auto& b = f.dir[j][y];
          const auto& dp = f.dir[k][plus];
          return cross(a, b) * cross(f.apex[i] - f.apex[k], dp) + cross(f.apex[j] - f.apex[i], b) * cross(a, dp);
        });
        perm.points.push_back({pair_point::origin::crossing, x, y, from_signs(sm, sp)});
      }
    }
    for (const pair_point& p : perm.points) {
      if (p.against_k == location::inside) ++perm.inside;
      else if (p.against_k == location::boundary) ++perm.boundary;
      else ++perm.outside;
    }
    perm.satisfied = perm.inside >= 1 || perm.boundary >= 3;
    perm.tie = pr.take_tie();
    out.verdict = out.verdict && perm.satisfied;
    out.permutations.push_back(std::move(perm));
  }
  if (!out.verdict) out.failed_step = 4;
  return out;
}

}  // namespace detail

criterion_result evaluate_criterion(const grasp& g) { return detail::criterion_of(detail::prepared(g)); }

}  // namespace concur
