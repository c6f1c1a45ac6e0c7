// The JSON of the critical friction coefficient and of the friction profile
// (docs/cli.md, "critical_mu" and "concur profile").
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "concur/critical_friction.hpp"
#include "concur/polygon.hpp"
#include "concur/io.hpp"

namespace concur {
namespace {

using ojson = nlohmann::ordered_json;

ojson number_or_null(double x) { return std::isfinite(x) ? ojson(x) : ojson(nullptr); }

ojson value_json(const critical_value& v, int digits) {
  ojson o;
  o["infinite"] = v.infinite;
  o["mu"] = v.mu ? ojson(to_string(*v.mu)) : ojson(nullptr);
  o["approx"] = number_or_null(v.approx);
  o["decimal"] = v.mu_decimal(digits);
  o["u"] = v.rational_value ? ojson(to_string(*v.rational_value)) : ojson(nullptr);
  if (v.infinite) {
    o["polynomial"] = nullptr;
    o["u_interval"] = nullptr;
  } else {
    ojson p = ojson::array();
    for (const mpz_class& c : v.polynomial) p.push_back(c.get_str());
    o["polynomial"] = p;
    o["u_interval"] = {to_string(v.lower), to_string(v.upper)};
  }
  ojson events = ojson::array();
  for (const friction_event_info& e : v.events) {
    ojson x = {{"event", to_string(e.kind)}, {"contacts", e.contacts}};
    if (e.kind != friction_event::sector_appears)
      x["boundaries"] = e.boundaries.empty() ? ojson(nullptr) : ojson(e.boundaries);
    events.push_back(x);
  }
  o["events"] = events;
  return o;
}

ojson verdicts_json(const profile_verdicts& v) {
  return {{"criterion", v.criterion},
          {"polygon_kind", to_string(v.kind)},
          {"bounded", v.bounded},
          {"force_closure", v.force_closure}};
}

std::string dump(const ojson& o) { return o.dump(-1, ' ', false, ojson::error_handler_t::replace); }

}  // namespace

std::string critical_mu_json(const grasp& g, int digits) {
  const critical_friction c = critical_mu(g);
  ojson o;
  o["parameter"] = c.parameter == friction_parameter::mu ? "mu" : "scale";
  o["force_closure"] = value_json(c.force_closure, digits);
  o["polygon"] = value_json(c.polygon, digits);
  o["margin"] = number_or_null(friction_margin(g, c));
  o["judgments"] = c.judgments;
  return dump(o);
}

std::string profile_json(const grasp& g, int digits) {
  const friction_profile p = profile(g);
  ojson o;
  o["parameter"] = p.parameter == friction_parameter::mu ? "mu" : "scale";
  ojson points = ojson::array();
  for (const profile_point& b : p.breakpoints) {
    ojson x = value_json(b.at, digits);
    x["verdicts"] = b.verdicts ? verdicts_json(*b.verdicts) : ojson(nullptr);
    points.push_back(x);
  }
  o["breakpoints"] = points;
  ojson pieces = ojson::array();
  for (std::size_t k = 0; k < p.pieces.size(); ++k) {
    const profile_piece& piece = p.pieces[k];
    ojson x;
    x["from"] = k;  // index into breakpoints
    x["to"] = k + 1 < p.breakpoints.size() ? ojson(k + 1) : ojson(nullptr);
    x["sample"] = to_string(piece.sample);
    x["verdicts"] = verdicts_json(piece.verdicts);
    pieces.push_back(x);
  }
  o["pieces"] = pieces;
  return dump(o);
}

}  // namespace concur
