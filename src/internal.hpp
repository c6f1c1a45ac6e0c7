#pragma once
// Internal entry points working on a prepared grasp, so that judge() prepares once.

#include "concur/criterion.hpp"
#include "concur/forces.hpp"
#include "concur/sector.hpp"
#include "exact/prepared.hpp"

namespace concur::detail {

std::array<sector_info, 3> sectors_of(const prepared& p);
criterion_result criterion_of(const prepared& p);
force_closure_result force_closure_of(const prepared& p, const grasp& g);

/// Location of apex r_p against the closed sector S_k (p != k).
location locate_apex(const prepared& pr, int p, int k);

/// Builds a grasp in place (a reader fills the members, then validates):
/// each rational is allocated once, not moved through temporaries.
struct grasp_access {
  static grasp blank() { return grasp(); }
  static std::array<contact, 3>& contacts(grasp& g) { return g.contacts_; }
  static rational& mu(grasp& g) { return g.mu_; }
  /// The constructor's checks; throws as it does.  `canonical`: every
  /// rational is in lowest terms already (read_rational's are).
  static void validate(grasp& g, bool canonical) { g.validate(canonical); }
};

/// parse_rational into `out`, reusing its storage; `out` is in lowest terms.
void read_rational(std::string_view text, std::string_view field, rational& out);

}  // namespace concur::detail
