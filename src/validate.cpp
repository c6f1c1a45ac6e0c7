// Validating float verdicts against the exact judgment (concur validate).
#include "concur/validate.hpp"

#include "concur/critical_friction.hpp"
#include "concur/generate.hpp"

#include <nlohmann/json.hpp>

#include "json_line.hpp"

#include <cmath>
#include <cstdio>
#include <istream>
#include <map>
#include <set>
#include <sstream>

namespace concur {

const char* to_string(verdict_kind v) {
  switch (v) {
    case verdict_kind::criterion: return "criterion";
    case verdict_kind::exists: return "exists";
    case verdict_kind::force_closure: return "force_closure";
  }
  return "?";
}

const char* to_string(mismatch_class c) {
  switch (c) {
    case mismatch_class::exact_tie: return "exact tie";
    case mismatch_class::near_tie: return "near tie";
    case mismatch_class::fragile: return "fragile";
    case mismatch_class::gross: return "gross";
  }
  return "?";
}

int gravity(mismatch_class c) {
  switch (c) {
    case mismatch_class::exact_tie: return 0;
    case mismatch_class::near_tie: return 1;
    case mismatch_class::fragile: return 2;
    case mismatch_class::gross: return 3;
  }
  return 3;
}

mismatch_class classify(tie_level level) {
  switch (level) {
    case tie_level::exact: return mismatch_class::exact_tie;
    case tie_level::near: return mismatch_class::near_tie;
    case tie_level::none: break;
  }
  return mismatch_class::gross;
}

void add_comparison(validation_report& report, const std::string& id, const judge_result& exact,
                    const claimed_verdicts& claimed) {
  const std::array<std::optional<bool>, 3> claims = {claimed.criterion, claimed.exists, claimed.force_closure};
  const std::array<bool, 3> truth = {exact.criterion.verdict, exact.exists(), exact.forces.force_closure};
  const std::array<tie_level, 3> ties = {exact.ties.criterion, exact.ties.polygon, exact.ties.force_closure};
  for (const sector_info& s : exact.sectors)
    if (s.pyramid_edges > 0 && s.half_angle_deg && s.cone_half_angle_deg && *s.cone_half_angle_deg > 0) {
      const double narrowing = 1 - *s.half_angle_deg / *s.cone_half_angle_deg;
      ++report.pyramid_sectors;
      report.pyramid_narrowing_sum += narrowing;
      report.pyramid_narrowing_max = std::max(report.pyramid_narrowing_max, narrowing);
    }
  for (int v = 0; v < 3; ++v) {
    if (!claims[v]) continue;
    const mismatch_class cls = classify(ties[v]);
    ++report.matrices[v][truth[v]][*claims[v]];
    ++report.tie_counts[v][static_cast<int>(cls)];
    if (truth[v] != *claims[v]) {
      ++report.mismatch_counts[v][static_cast<int>(cls)];
      report.mismatches.push_back({id, static_cast<verdict_kind>(v), truth[v], *claims[v], cls, std::nullopt});
    }
  }
  if (claimed.sectors)
    for (std::size_t i = 0; i < 3; ++i) {
      const bool t = exact.sectors[i].exists, c = (*claimed.sectors)[i];
      ++report.sector_matrix[t][c];
      if (t == c) continue;
      const mismatch_class cls = classify(exact.sectors[i].tie);
      ++report.sector_mismatch_counts[static_cast<int>(cls)];
      report.value_mismatches.push_back(
          {id, "sectors[" + std::to_string(i) + "]", t ? "true" : "false", c ? "true" : "false", cls});
    }
  if (claimed.kind) {
    const polygon_kind t = exact.polygons.concurrent.kind, c = *claimed.kind;
    ++report.kind_matrix[static_cast<int>(t)][static_cast<int>(c)];
    if (t != c) {
      const mismatch_class cls = classify(exact.ties.polygon);
      ++report.kind_mismatch_counts[static_cast<int>(cls)];
      report.value_mismatches.push_back({id, "polygon_kind", to_string(t), to_string(c), cls});
    }
  }
}

namespace {

const char* class_key(mismatch_class c) {
  switch (c) {
    case mismatch_class::exact_tie: return "exact_tie";
    case mismatch_class::near_tie: return "near_tie";
    case mismatch_class::fragile: return "fragile";
    case mismatch_class::gross: return "gross";
  }
  return "?";
}

/// The relative friction margins of g's verdicts (criterion, exists, force
/// closure, the polygon's kind): the distance from g's mu (1 for a per-contact grasp's scale) to
/// the nearest breakpoint of its friction profile where the verdict changes.
std::array<double, 4> friction_margins(const grasp& g) {  // criterion, exists, force closure, polygon kind
  const friction_profile p = profile(g);
  const rational mu = p.parameter == friction_parameter::scale ? rational(1) : g.friction_coefficient();
  std::array<double, 4> out = {HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL};
  if (mu == 0) return out;
  auto flags = [](const profile_verdicts& v) {
    return std::array<int, 4>{v.criterion, v.kind == polygon_kind::polygon, v.force_closure, static_cast<int>(v.kind)};
  };
  for (std::size_t k = 1; k < p.breakpoints.size(); ++k) {
    const std::array<int, 4> before = flags(p.pieces[k - 1].verdicts), after = flags(p.pieces[k].verdicts);
    std::array<int, 4> at = before;
    if (p.breakpoints[k].verdicts) at = flags(*p.breakpoints[k].verdicts);
    const auto [lo, hi] = p.breakpoints[k].at.mu_bounds(64);
    // |mu - b| / mu from the bounds of b: the nearer end.
    const rational d = mu < lo ? rational(lo - mu) : mu > hi ? rational(mu - hi) : rational(0);
    const double margin = mpq_class(d / mu).get_d();
    for (std::size_t v = 0; v < 4; ++v)
      if (before[v] != after[v] || at[v] != before[v]) out[v] = std::min(out[v], margin);
  }
  return out;
}

}  // namespace

validation_report validate_streams(std::istream& grasps, std::istream& verdicts, const read_options& options,
                                   const validate_options& classes) {
  validation_report report;
  report.as_double = options.as_double;
  // Verdicts first (small records), keyed by the compact JSON of their id.
  std::map<std::string, claimed_verdicts> claims;
  std::set<std::string> duplicates;
  std::string line;
  std::size_t n = 0;
  while (read_line(verdicts, line)) {
    ++n;
    try {
      // The grasps' reader: strict JSON (no duplicate keys, bounded nesting)
      // and the id in the canonical form read_record gives it.
      static const std::vector<std::string_view> verdict_members = {"criterion", "exists", "force_closure", "error",
                                                                    "sectors", "polygon_kind"};
      const detail::json_line parsed = detail::parse_json_line(line, verdict_members);
      const nlohmann::json& j = parsed.dom;
      if (!j.is_object() || parsed.id.empty()) throw std::invalid_argument("id: missing");
      if (j.contains("error")) throw std::invalid_argument("id " + parsed.id + " carries an error, no verdicts");
      const std::string at = "verdicts line " + std::to_string(n) + " (id " + parsed.id + "): ";
      // A misspelled verdict would compare nothing: every key must be one
      // a verdict line or a `concur judge` line has.
      static const std::set<std::string> known = {"id", "criterion", "exists", "force_closure", "error",
                                                  "sectors", "polygon", "cross_check", "equilibrium_polygon",
                                                  "internal_force", "polygon_kind", "critical_mu"};
      for (const auto& item : j.items())
        if (!known.count(item.key()))
          report.unknown_keys.push_back(at + "unknown key " + nlohmann::json(item.key()).dump() +
                                        " (verdicts are criterion, exists, force_closure)");
      claimed_verdicts c;
      auto get = [&](const char* key, std::optional<bool>& slot) {
        if (!j.contains(key)) return;
        if (j[key].is_null()) {
          report.null_verdicts.push_back(at + key + " is null: not compared");
          return;
        }
        // `concur judge` output works as a verdict file too: criterion.verdict.
        const auto& v = j[key].is_object() && j[key].contains("verdict") ? j[key]["verdict"] : j[key];
        if (!v.is_boolean()) throw std::invalid_argument(std::string(key) + ": expected true or false");
        slot = v.get<bool>();
      };
      get("criterion", c.criterion);
      get("exists", c.exists);
      get("force_closure", c.force_closure);
      // Sectors as three booleans (the objects of `concur judge` output are
      // not compared: a verdicts file says so explicitly).
      if (j.contains("sectors") && !j["sectors"].is_null() &&
          !(j["sectors"].is_array() && !j["sectors"].empty() && j["sectors"][0].is_object())) {
        const auto& a = j["sectors"];
        if (!a.is_array() || a.size() != 3 || !a[0].is_boolean() || !a[1].is_boolean() || !a[2].is_boolean())
          throw std::invalid_argument("sectors: expected [true|false, true|false, true|false]");
        c.sectors = std::array<bool, 3>{a[0].get<bool>(), a[1].get<bool>(), a[2].get<bool>()};
      } else if (j.contains("sectors") && j["sectors"].is_null()) {
        report.null_verdicts.push_back(at + "sectors is null: not compared");
      }
      if (j.contains("polygon_kind")) {
        const auto& k = j["polygon_kind"];
        if (k.is_null()) {
          report.null_verdicts.push_back(at + "polygon_kind is null: not compared");
        } else {
          static const std::map<std::string, polygon_kind> kinds = {{"empty", polygon_kind::empty},
                                                                    {"point", polygon_kind::point},
                                                                    {"segment", polygon_kind::segment},
                                                                    {"polygon", polygon_kind::polygon}};
          const auto it = k.is_string() ? kinds.find(k.get<std::string>()) : kinds.end();
          if (it == kinds.end())
            throw std::invalid_argument("polygon_kind: expected \"empty\", \"point\", \"segment\" or \"polygon\", got " +
                                        k.dump());
          c.kind = it->second;
        }
      }
      if (!c.criterion && !c.exists && !c.force_closure && !c.sectors && !c.kind)
        throw std::invalid_argument("id " + parsed.id +
                                    ": no verdict (criterion, exists or force_closure, true or false; sectors; "
                                    "polygon_kind)");
      ++report.verdict_lines;
      if (!claims.emplace(parsed.id, c).second) duplicates.insert(parsed.id);
    } catch (const std::exception& e) {
      report.invalid.push_back("verdicts line " + std::to_string(n) + ": " + e.what());
    }
  }
  std::set<std::string> seen;
  n = 0;
  while (read_line(grasps, line)) {
    ++n;
    const record r = read_record(line, options);
    if (!r.value) {
      report.invalid.push_back("grasps line " + std::to_string(n) + " (id " + r.id + "): " + r.error);
      claims.erase(r.id);  // not unknown: the grasp was there but unreadable
      continue;
    }
    ++report.grasps_read;
    if (!options.as_double && !holds_only_doubles(*r.value)) ++report.not_double_grasps;
    if (!seen.insert(r.id).second) {
      duplicates.insert(r.id);
      continue;
    }
    auto it = claims.find(r.id);
    if (it == claims.end()) {
      report.missing_ids.push_back(r.id);
      continue;
    }
    const std::size_t before = report.mismatches.size(), values_before = report.value_mismatches.size();
    add_comparison(report, r.id, judge(*r.value), it->second);
    claims.erase(it);
    if (classes.fragile_margin > 0 &&
        (report.mismatches.size() > before || report.value_mismatches.size() > values_before)) {
      // The friction margin of each mismatch; gross ones within the
      // threshold are fragile.
      std::optional<std::array<double, 4>> margins;
      try {
        margins = friction_margins(*r.value);
      } catch (const std::exception&) {
        // Beyond the critical friction coefficient's limits (numbers of
        // widely mixed magnitudes): no margin, the class stays as it is.
      }
      for (std::size_t k = before; margins && k < report.mismatches.size(); ++k) {
        mismatch& m = report.mismatches[k];
        const int v = static_cast<int>(m.verdict);
        m.friction_margin = (*margins)[static_cast<std::size_t>(v)];
        if (m.cls == mismatch_class::gross && *m.friction_margin < classes.fragile_margin) {
          --report.mismatch_counts[v][static_cast<int>(mismatch_class::gross)];
          ++report.mismatch_counts[v][static_cast<int>(mismatch_class::fragile)];
          --report.tie_counts[v][static_cast<int>(mismatch_class::gross)];
          ++report.tie_counts[v][static_cast<int>(mismatch_class::fragile)];
          m.cls = mismatch_class::fragile;
        }
      }
      for (std::size_t k = values_before; margins && k < report.value_mismatches.size(); ++k) {
        value_mismatch& m = report.value_mismatches[k];
        if (m.what != "polygon_kind" || m.cls != mismatch_class::gross || !((*margins)[3] < classes.fragile_margin))
          continue;
        --report.kind_mismatch_counts[static_cast<int>(mismatch_class::gross)];
        ++report.kind_mismatch_counts[static_cast<int>(mismatch_class::fragile)];
        m.cls = mismatch_class::fragile;
      }
    }
  }
  for (const auto& [id, c] : claims) report.unknown_ids.push_back(id);
  report.duplicate_ids.assign(duplicates.begin(), duplicates.end());
  return report;
}

bool fails(const validation_report& r, mismatch_class threshold) {
  for (const mismatch& m : r.mismatches)
    if (gravity(m.cls) >= gravity(threshold)) return true;
  for (const value_mismatch& m : r.value_mismatches)
    if (gravity(m.cls) >= gravity(threshold)) return true;
  return !r.unknown_ids.empty() || !r.missing_ids.empty() || !r.duplicate_ids.empty() || !r.invalid.empty() ||
         !r.unknown_keys.empty();
}

std::string to_text(const validation_report& r, const report_options& options) {
  std::ostringstream os;
  const std::size_t most = options.max_list;
  os << (r.as_double ? "grasps read as the nearest binary64 values (--as-double), as float code reads them\n"
                     : "grasps read exactly as written (without --as-double)\n");
  if (r.not_double_grasps > 0)
    os << "warning: " << r.not_double_grasps << " of " << r.grasps_read
       << " grasps hold numbers that are not binary64 values: float code judged their roundings, these verdicts "
          "are for the exact values; validate with --as-double (or a corpus from generate --as-double)\n";
  if (r.pyramid_sectors > 0) {
    os << "pyramids: " << r.pyramid_sectors
       << " sectors beside their circular cones' (docs/pyramids.md): half-angle narrowed by "
       << 100 * r.pyramid_narrowing_sum / static_cast<double>(r.pyramid_sectors) << "% on average, at most "
       << 100 * r.pyramid_narrowing_max << "%\n";
  }
  for (int v = 0; v < 3; ++v) {
    const auto& m = r.matrices[v];
    const std::size_t n = m[0][0] + m[0][1] + m[1][0] + m[1][1];
    if (n == 0) continue;
    const auto& c = r.mismatch_counts[v];
    os << to_string(static_cast<verdict_kind>(v)) << ": " << n << " compared, " << (m[0][1] + m[1][0])
       << " mismatches (exact tie " << c[0] << ", near tie " << c[1] << ", gross " << c[2] << ", fragile " << c[3]
       << ")\n"
       << "                 claimed true  claimed false\n"
       << "    exact true   " << std::string(12 - std::min<std::size_t>(12, std::to_string(m[1][1]).size()), ' ')
       << m[1][1] << "  " << std::string(13 - std::min<std::size_t>(13, std::to_string(m[1][0]).size()), ' ') << m[1][0]
       << "\n"
       << "    exact false  " << std::string(12 - std::min<std::size_t>(12, std::to_string(m[0][1]).size()), ' ')
       << m[0][1] << "  " << std::string(13 - std::min<std::size_t>(13, std::to_string(m[0][0]).size()), ' ') << m[0][0]
       << "\n";
    const auto& t = r.tie_counts[v];
    os << "    compared by class: exact tie " << t[0] << ", near tie " << t[1] << ", gross " << t[2] << ", fragile "
       << t[3] << "\n";
  }
  auto classes_text = [](const std::array<std::size_t, 4>& c) {
    return "(exact tie " + std::to_string(c[0]) + ", near tie " + std::to_string(c[1]) + ", gross " +
           std::to_string(c[2]) + ", fragile " + std::to_string(c[3]) + ")";
  };
  {
    const auto& m = r.sector_matrix;
    const std::size_t n = m[0][0] + m[0][1] + m[1][0] + m[1][1];
    if (n > 0)
      os << "sectors: " << n << " compared (each sector), " << (m[0][1] + m[1][0]) << " mismatches "
         << classes_text(r.sector_mismatch_counts) << "; exact true claimed false " << m[1][0]
         << ", exact false claimed true " << m[0][1] << "\n";
  }
  {
    std::size_t n = 0, wrong = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        n += r.kind_matrix[a][b];
        if (a != b) wrong += r.kind_matrix[a][b];
      }
    if (n > 0) {
      os << "polygon_kind: " << n << " compared, " << wrong << " mismatches " << classes_text(r.kind_mismatch_counts)
         << "\n    exact \\ claimed   empty   point segment polygon\n";
      for (int a = 0; a < 4; ++a) {
        char row[96];
        std::snprintf(row, sizeof row, "    %-16s%7zu %7zu %7zu %7zu\n", to_string(static_cast<polygon_kind>(a)),
                      r.kind_matrix[a][0], r.kind_matrix[a][1], r.kind_matrix[a][2], r.kind_matrix[a][3]);
        os << row;
      }
    }
  }
  if (!r.mismatches.empty() || !r.value_mismatches.empty()) {
    os << "mismatches:\n";
    for (std::size_t i = 0; i < r.mismatches.size() && i < most; ++i) {
      const auto& x = r.mismatches[i];
      os << "  id " << x.id << ": " << to_string(x.verdict) << " exact " << (x.exact ? "true" : "false") << ", claimed "
         << (x.claimed ? "true" : "false") << " (" << to_string(x.cls);
      if (x.friction_margin) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.3g", *x.friction_margin);
        os << ", friction margin " << (std::isinf(*x.friction_margin) ? std::string("inf") : std::string(buf));
      }
      os << ")\n";
    }
    if (r.mismatches.size() > most) os << "  (+" << r.mismatches.size() - most << " more)\n";
    for (std::size_t i = 0; i < r.value_mismatches.size() && i < most; ++i) {
      const auto& x = r.value_mismatches[i];
      os << "  id " << x.id << ": " << x.what << " exact " << x.exact << ", claimed " << x.claimed << " ("
         << to_string(x.cls) << ")\n";
    }
    if (r.value_mismatches.size() > most) os << "  (+" << r.value_mismatches.size() - most << " more)\n";
  }
  auto list = [&](const char* what, const std::vector<std::string>& ids) {
    if (ids.empty()) return;
    os << what << " (" << ids.size() << "):";
    for (std::size_t i = 0; i < ids.size() && i < most; ++i) os << " " << ids[i];
    if (ids.size() > most) os << " (+" << ids.size() - most << " more)";
    os << "\n";
  };
  list("unknown ids, verdicts without a grasp", r.unknown_ids);
  list("missing ids, grasps without a verdict", r.missing_ids);
  list("duplicate ids", r.duplicate_ids);
  auto lines = [&](const char* what, const std::vector<std::string>& items) {
    if (items.empty()) return;
    os << what << " (" << items.size() << "):\n";
    for (std::size_t i = 0; i < items.size() && i < most; ++i) os << "  " << items[i] << "\n";
    if (items.size() > most) os << "  (+" << items.size() - most << " more)\n";
  };
  lines("unknown keys in verdict lines", r.unknown_keys);
  lines("null verdicts, not compared", r.null_verdicts);
  lines("unreadable lines", r.invalid);
  if (r.clean()) os << "no mismatches\n";
  return os.str();
}

std::string to_json(const validation_report& r) {
  // Counts by class, in the order the JSON has always had (fragile last).
  auto classes_json = [](const std::array<std::size_t, 4>& c) {
    return nlohmann::ordered_json{{"exact_tie", c[0]}, {"near_tie", c[1]}, {"gross", c[2]}, {"fragile", c[3]}};
  };
  auto confusion_json = [](const confusion_matrix& m) {
    return nlohmann::ordered_json{{"exact_true_claimed_true", m[1][1]},
                                  {"exact_true_claimed_false", m[1][0]},
                                  {"exact_false_claimed_true", m[0][1]},
                                  {"exact_false_claimed_false", m[0][0]}};
  };
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  nlohmann::ordered_json verdicts = nlohmann::ordered_json::object();
  for (int v = 0; v < 3; ++v) {
    const auto& m = r.matrices[v];
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    o["compared"] = m[0][0] + m[0][1] + m[1][0] + m[1][1];
    o["confusion"] = confusion_json(m);
    o["mismatches"] = classes_json(r.mismatch_counts[v]);
    o["compared_by_class"] = classes_json(r.tie_counts[v]);
    verdicts[to_string(static_cast<verdict_kind>(v))] = o;
  }
  {
    const auto& m = r.sector_matrix;
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    o["compared"] = m[0][0] + m[0][1] + m[1][0] + m[1][1];
    o["confusion"] = confusion_json(m);
    o["mismatches"] = classes_json(r.sector_mismatch_counts);
    verdicts["sectors"] = o;
    nlohmann::ordered_json k = nlohmann::ordered_json::object();
    std::size_t n = 0;
    nlohmann::ordered_json conf = nlohmann::ordered_json::object();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        n += r.kind_matrix[a][b];
        conf[std::string("exact_") + to_string(static_cast<polygon_kind>(a)) + "_claimed_" +
             to_string(static_cast<polygon_kind>(b))] = r.kind_matrix[a][b];
      }
    k["compared"] = n;
    k["confusion"] = conf;
    k["mismatches"] = classes_json(r.kind_mismatch_counts);
    verdicts["polygon_kind"] = k;
  }
  out["reading"] = r.as_double ? "as_double" : "exact";
  out["not_double_grasps"] = r.not_double_grasps;
  if (r.pyramid_sectors > 0)  // additive: only when there are pyramids
    out["pyramid"] = {{"sectors", r.pyramid_sectors},
                      {"narrowing_mean", r.pyramid_narrowing_sum / static_cast<double>(r.pyramid_sectors)},
                      {"narrowing_max", r.pyramid_narrowing_max}};
  out["verdicts"] = verdicts;
  // Ids are JSON text in canonical form (valid JSON): they go into the
  // output as values, verbatim (a tree would turn 1e400 into null), through
  // placeholder strings replaced after the dump.
  std::vector<const std::string*> id_texts;
  auto id_value = [&](const std::string& id) {
    id_texts.push_back(&id);
    return std::string(1, '\x01') + std::to_string(id_texts.size() - 1) + '\x01';
  };
  auto id_values = [&](const std::vector<std::string>& ids) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& id : ids) a.push_back(id_value(id));
    return a;
  };
  nlohmann::ordered_json ms = nlohmann::ordered_json::array();
  for (const auto& x : r.mismatches)
    ms.push_back({{"id", id_value(x.id)},
                  {"verdict", to_string(x.verdict)},
                  {"exact", x.exact},
                  {"claimed", x.claimed},
                  {"class", class_key(x.cls)},
                  // null: not computed; a number beyond binary64 (never changes) as the string "inf"
                  {"friction_margin", !x.friction_margin                 ? nlohmann::ordered_json(nullptr)
                                      : std::isinf(*x.friction_margin) ? nlohmann::ordered_json("inf")
                                                                       : nlohmann::ordered_json(*x.friction_margin)}});
  for (const auto& x : r.value_mismatches)  // after the verdicts' (additive): sectors and polygon kinds
    ms.push_back({{"id", id_value(x.id)},
                  {"verdict", x.what},
                  {"exact", x.what == "polygon_kind" ? nlohmann::ordered_json(x.exact) : nlohmann::ordered_json(x.exact == "true")},
                  {"claimed", x.what == "polygon_kind" ? nlohmann::ordered_json(x.claimed)
                                                      : nlohmann::ordered_json(x.claimed == "true")},
                  {"class", class_key(x.cls)},
                  {"friction_margin", nullptr}});
  out["mismatches"] = ms;
  out["unknown_ids"] = id_values(r.unknown_ids);
  out["missing_ids"] = id_values(r.missing_ids);
  out["duplicate_ids"] = id_values(r.duplicate_ids);
  out["invalid"] = r.invalid;
  out["unknown_keys"] = r.unknown_keys;
  out["null_verdicts"] = r.null_verdicts;
  const std::string text = out.dump();
  // A placeholder dumps as the string "\u0001N\u0001"; every other string
  // of the tree starts otherwise (fixed names, and messages that start with
  // "verdicts line" or "grasps line"), and the ids go in after the scan.
  std::string result;
  result.reserve(text.size());
  const std::string mark = "\"\\u0001";
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, mark.size(), mark) == 0) {
      std::size_t j = i + mark.size(), k = j;
      while (k < text.size() && text[k] >= '0' && text[k] <= '9') ++k;
      if (k > j && text.compare(k, 7, "\\u0001\"") == 0) {
        result += *id_texts[std::stoul(text.substr(j, k - j))];
        i = k + 7;
        continue;
      }
    }
    result += text[i++];
  }
  return result;
}

}  // namespace concur
