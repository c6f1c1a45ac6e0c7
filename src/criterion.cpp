// The paper's existence criterion (Steps 1 and 4), every sign exact.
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
bool apex_on_ray(const prepared& pr, int p, int q, side sd, tie_record& tie) {
  return tie(pr.sign(apex_and_ray{apex_and_ray::off_line, p, q, sd})) == 0 &&
         tie(pr.sign(apex_and_ray{apex_and_ray::along, p, q, sd})) > 0;
}

location locate_apex(const prepared& pr, int p, int k, tie_record& tie) {
  const int sm = tie(pr.sign(apex_against_boundary{p, k, minus}));
  const int sp = tie(pr.sign(apex_against_boundary{p, k, plus}));
  return from_signs(sm, sp);
}

}  // namespace

criterion_result criterion_of(const prepared& pr) {
  criterion_result out;
  if (!pr.all_sectors_exist()) {
    out.failed_step = 1;
    return out;
  }
  out.verdict = true;
  out.permutations.reserve(3);
  const sign_oracle::upward_scope upward(pr.signs());  // every sign below; no approximations
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    tie_record tie;  // the permutation's signs
    permutation_result perm;
    perm.i = i + 1;
    perm.j = j + 1;
    perm.k = k + 1;
    perm.points.reserve(6);
    // Two distinct ray pairs meet at the same point only at an apex (rays from one
    // apex along d- and d+ share nothing else), so P_ij is: the apexes lying on the
    // other sector's rays (this covers collinear overlaps, whose endpoints are such
    // apexes), plus the crossings at positive parameters on both rays.
    if (apex_on_ray(pr, i, j, minus, tie) || apex_on_ray(pr, i, j, plus, tie))
      perm.points.push_back({pair_point::origin::apex_i, 0, 0, locate_apex(pr, i, k, tie)});
    if (apex_on_ray(pr, j, i, minus, tie) || apex_on_ray(pr, j, i, plus, tie))
      perm.points.push_back({pair_point::origin::apex_j, 0, 0, locate_apex(pr, j, k, tie)});
    // The filter's shared subexpressions, once per permutation and crossing:
    // the quick values of the crossing predicates (their eval() on them).
    const frame<filtered>& ff = pr.filter_frame();
    const vec2<filtered> e = ff.apex[j] - ff.apex[i], rik = ff.apex[i] - ff.apex[k];
    const std::array<filtered, 2> apex_side = {against_boundary(ff, k, minus, rik), against_boundary(ff, k, plus, rik)};
    for (const side x : {minus, plus}) {
      for (const side y : {minus, plus}) {
        const vec2<filtered>&a_f = ff.dir[i][x], &b_f = ff.dir[j][y];
        const filtered ab = cross(a_f, b_f), eb = cross(e, b_f);
        const int sd = tie(pr.sign(rays_orientation{i, x, j, y}, ab));
        if (sd == 0) continue;  // parallel: no crossing, collinear overlaps handled above
        // r_i + t a = r_j + u b with t = cross(e, b) / den, u = cross(e, a) / den, e = r_j - r_i.
        const int st = tie(pr.sign(apex_offset_against_ray{i, j, j, y}, eb));
        if (st != sd) continue;  // t <= 0: t = 0 is apex r_i, counted above
        const int su = tie(pr.sign(apex_offset_against_ray{i, j, i, x}, cross(e, a_f)));
        if (su != sd) continue;
        std::array<int, 2> against{};
        for (const side s : {minus, plus}) {
          const filtered quick = crossing_against_boundary::eval(ab, eb, apex_side[s], against_boundary(ff, k, s, a_f));
          against[s] = sd * tie(pr.sign(crossing_against_boundary{i, x, j, y, k, s}, quick));
        }
        perm.points.push_back({pair_point::origin::crossing, x, y, from_signs(against[minus], against[plus])});
      }
    }
    for (const pair_point& p : perm.points) {
      if (p.against_k == location::inside) ++perm.inside;
      else if (p.against_k == location::boundary) ++perm.boundary;
      else ++perm.outside;
    }
    perm.satisfied = perm.inside >= 1 || perm.boundary >= 3;
    perm.tie = tie.level();
    out.verdict = out.verdict && perm.satisfied;
    out.permutations.push_back(std::move(perm));
  }
  if (!out.verdict) out.failed_step = 4;
  return out;
}

}  // namespace detail

criterion_result evaluate_criterion(const grasp& g) { return detail::criterion_of(detail::prepared(g)); }

}  // namespace concur
