#pragma once
// The readers' back door into concur::grasp: a grasp built in place, its
// numbers read without temporaries (src/io_read.cpp, src/grasp.cpp).

#include <string_view>

#include "concur/grasp.hpp"

namespace concur::detail {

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
