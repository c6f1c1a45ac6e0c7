// The JSON Lines contract: reading, writing, streams, ids and bad input.
#include <concur/generate.hpp>
#include <concur/io.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <thread>

#include "support.hpp"

using concur::rational;
using concur::test::q;

namespace {

const char* good =
    R"({"id": 7, "mu": 1, "contacts": [{"position": [0,0,0], "normal": [1,1,0]}, {"position": [4,0,0], "normal": [-1,1,0]}, {"position": [2,4,0], "normal": [0,-1,0]}]})";

std::string with(const std::string& from, const std::string& to) {
  std::string s = good;
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

std::string error_of(const std::string& line, concur::read_options opt = {}) {
  bool failed = false;
  const auto out = nlohmann::json::parse(concur::judge_line(line, opt, failed));
  EXPECT_TRUE(failed) << line;
  EXPECT_TRUE(out.contains("error")) << line;
  return out.value("error", "");
}

}  // namespace

TEST(io, numbers_are_the_exact_decimals_they_spell) {
  const auto g = concur::parse_grasp(with(R"("mu": 1)", R"("mu": 0.1)"));
  EXPECT_EQ(g.friction_coefficient(), q(1, 10));
  const auto d = concur::parse_grasp(with(R"("mu": 1)", R"("mu": 0.1)"), {true});
  EXPECT_EQ(d.friction_coefficient(), rational(0.1));
  EXPECT_NE(d.friction_coefficient(), q(1, 10));
  const auto s = concur::parse_grasp(with(R"("position": [4,0,0])", R"("position": ["8/2", "-0.0", "0e5"])"));
  EXPECT_EQ(s[1].position[0], q(4));
  // Integers beyond 64 bits and decimals beyond binary64 range stay exact.
  const auto big = concur::parse_grasp(with(R"("mu": 1)", R"("mu": 123456789012345678901234567890)"));
  EXPECT_EQ(big.friction_coefficient(), rational(mpz_class("123456789012345678901234567890")));
  const auto huge = concur::parse_grasp(with(R"("mu": 1)", R"("mu": 1e400)"));
  EXPECT_GT(huge.friction_coefficient(), rational(mpz_class(1) << 1300));
  const auto per = concur::parse_grasp(with(R"("normal": [1,1,0]})", R"("normal": [1,1,0], "mu": "3/4"})"));
  EXPECT_EQ(per.friction_coefficient(0), q(3, 4));
}

TEST(io, bad_records_name_the_field) {
  struct row {
    std::string line;
    std::string field;
  };
  const std::vector<row> rows = {
      {"not json", "invalid JSON"},
      {good + std::string(" x"), "invalid JSON"},
      {std::string(good).substr(0, 60), "invalid JSON"},
      {"", "empty line"},
      {"[1,2,3]", "record: expected a JSON object"},
      {with(R"("id": 7, )", ""), "id: missing"},
      {with(R"("mu": 1, )", ""), "mu: missing"},
      {with(R"("mu": 1)", R"("mu": true)"), "mu: expected a number"},
      {with(R"("mu": 1)", R"("mu": "abc")"), "mu: not a number"},
      {with(R"("mu": 1)", R"("mu": "1/0")"), "mu: not a number: \"1/0\" (zero denominator)"},
      {with(R"("mu": 1)", R"("mu": -1)"), "mu: friction coefficient must be >= 0, got -1"},
      {with(R"("mu": 1)", R"("mu": 01)"), "invalid JSON"},
      {with(R"("mu": 1)", R"("mu": NaN)"), "invalid JSON"},
      {with(R"("mu": 1)", R"("mu": "1", "mu": 2)"), "duplicate key \"mu\""},
      {with(R"("position": [4,0,0])", R"("position": [4,0])"), "contacts[1].position: expected an array of 3"},
      {with(R"("position": [4,0,0])", R"("position": [4,0,"x"])"), "contacts[1].position[2]: not a number"},
      {with(R"("normal": [-1,1,0])", R"("normal": [0,0,0])"), "contacts[1].normal: inward normal must be non-zero"},
      {with(R"("normal": [-1,1,0])", R"("nromal": [0,0,0])"), "contacts[1].normal: missing"},
      {with(R"("position": [4,0,0])", R"("position": [0,0,0])"), "contacts: positions"},
      {with(R"("position": [2,4,0])", R"("position": [8,0,0])"), "collinear"},
      {R"({"id": 1, "mu": 1, "contacts": [1, 2]})", "contacts: expected an array of 3 contacts, got 2 elements"},
      {R"({"id": 1, "mu": 1, "contacts": [1, 2, 3]})", "contacts[0]: expected an object, got 1"},
  };
  for (const row& r : rows) {
    const std::string e = error_of(r.line);
    EXPECT_NE(e.find(r.field), std::string::npos) << r.line << "\n  -> " << e;
  }
  const std::string overflow = error_of(with(R"("mu": 1)", R"("mu": 1e400)"), {true});
  EXPECT_NE(overflow.find("mu: value"), std::string::npos) << overflow;
  EXPECT_NE(overflow.find("overflows binary64"), std::string::npos) << overflow;
}

TEST(io, stream_keeps_every_line_in_order_with_its_id) {
  std::stringstream in;
  in << with(R"("id": 7)", R"("id": "first")") << "\n"
     << "garbage\n"
     << with(R"("id": 7)", R"("id": {"run": [1, 2.5]})") << "\r\n"
     << "\n"
     << with(R"("mu": 1)", R"("mu": -3)").replace(1, 7, R"("id": 8)") << "\n"
     << good;  // no trailing newline: still a line
  std::stringstream out;
  EXPECT_EQ(concur::judge_stream(in, out, concur::read_options{}), 3u);
  std::vector<nlohmann::json> lines;
  std::string l;
  while (std::getline(out, l)) lines.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[0]["id"], "first");
  EXPECT_TRUE(lines[0]["criterion"]["verdict"].get<bool>());
  EXPECT_TRUE(lines[1]["id"].is_null());
  EXPECT_TRUE(lines[1].contains("error"));
  EXPECT_EQ(lines[2]["id"]["run"][1], 2.5);
  EXPECT_FALSE(lines[2].contains("error"));
  EXPECT_TRUE(lines[3].contains("error"));
  EXPECT_EQ(lines[4]["id"], 8);
  EXPECT_TRUE(lines[4].contains("error"));
  EXPECT_EQ(lines[5]["id"], 7);
  EXPECT_FALSE(lines[5].contains("error"));
}

TEST(io, a_repeated_id_is_an_error_line_naming_the_first) {
  // 5000 lines over several blocks: ids 0..4999 once each, then repeats of
  // 3 (a judged line), 4999 (the last one) and "bad" (whose own line was an
  // error); 1.0 is not 1 (ids compare as their JSON text).
  std::string input;
  auto line_with = [&](const std::string& id) { return with(R"("id": 7)", "\"id\": " + id); };
  for (int n = 0; n < 5000; ++n) input += line_with(std::to_string(n)) + "\n";
  input += R"({"id": "bad", "mu": 1})" "\n";
  input += line_with("3") + "\n" + line_with("1.0") + "\n" + line_with("4999") + "\n" + line_with("\"bad\"") + "\n";
  for (const unsigned threads : {1u, 2u}) {
    for (const bool unique : {true, false}) {
      concur::judge_options o;
      o.threads = threads;
      o.unique_ids = unique;
      std::stringstream in(input), out;
      const std::size_t failures = concur::judge_stream(in, out, o);
      std::vector<nlohmann::json> lines;
      for (std::string l; std::getline(out, l);) lines.push_back(nlohmann::json::parse(l));
      ASSERT_EQ(lines.size(), 5005u);
      for (int n = 0; n < 5000; ++n) ASSERT_FALSE(lines[n].contains("error")) << n;
      EXPECT_TRUE(lines[5000].contains("error"));
      EXPECT_FALSE(lines[5002].contains("error"));  // 1.0
      if (!unique) {
        EXPECT_EQ(failures, 1u);  // only the line without contacts
        EXPECT_FALSE(lines[5004].contains("error"));
        EXPECT_FALSE(lines[5001].contains("error"));
        continue;
      }
      EXPECT_EQ(failures, 4u) << threads;
      EXPECT_EQ(lines[5001]["id"], 3);
      EXPECT_EQ(lines[5001]["error"], "id: 3 repeats the id of line 4 (ids must be unique in a stream)");
      EXPECT_EQ(lines[5003]["error"], "id: 4999 repeats the id of line 5000 (ids must be unique in a stream)");
      EXPECT_EQ(lines[5004]["error"], "id: \"bad\" repeats the id of line 5001 (ids must be unique in a stream)");
    }
  }
}

TEST(io, output_has_the_contract_fields) {
  bool failed = true;
  const auto out = nlohmann::json::parse(concur::judge_line(good, concur::read_options{}, failed));
  EXPECT_FALSE(failed);
  ASSERT_EQ(out["sectors"].size(), 3u);
  for (const auto& s : out["sectors"])
    for (const char* k : {"exists", "tangent", "delta_deg", "half_angle_deg"}) EXPECT_TRUE(s.contains(k)) << k;
  for (const char* k : {"verdict", "failed_step", "permutations"}) EXPECT_TRUE(out["criterion"].contains(k)) << k;
  ASSERT_EQ(out["criterion"]["permutations"].size(), 3u);
  for (const char* k : {"i", "j", "k", "inside", "boundary", "outside", "satisfied"})
    EXPECT_TRUE(out["criterion"]["permutations"][0].contains(k)) << k;
  EXPECT_TRUE(out["criterion"]["failed_step"].is_null());
}

TEST(io, a_100_megabyte_line_is_one_clear_error_and_the_batch_goes_on) {
  std::string huge = R"({"id": "big", "mu": ")";
  huge.append(100u << 20, '7');
  huge += R"(", "contacts": []})";
  // Beyond the line limit (16 MiB by default) the line is not even kept; with
  // the limit raised it is read, and its number is refused by its length.
  for (const std::size_t limit : {std::size_t{16} << 20, std::size_t{128} << 20}) {
    concur::judge_options o;
    o.max_line_bytes = limit;
    for (const unsigned threads : {1u, 2u}) {
      o.threads = threads;
      std::stringstream in;
      in << huge << "\n" << good << "\n";
      std::stringstream out;
      EXPECT_EQ(concur::judge_stream(in, out, o), 1u);
      std::string first, second;
      std::getline(out, first);
      std::getline(out, second);
      const auto a = nlohmann::json::parse(first), b = nlohmann::json::parse(second);
      if (limit < huge.size()) {
        EXPECT_TRUE(a["id"].is_null());
        EXPECT_EQ(a["error"], "line of " + std::to_string(huge.size()) + " bytes, longer than the limit of " +
                                  std::to_string(limit) + " bytes: not read");
      } else {
        EXPECT_EQ(a["id"], "big");
        EXPECT_NE(a["error"].get<std::string>().find("mu: not a number"), std::string::npos);
        EXPECT_NE(a["error"].get<std::string>().find("longer than 100000 characters"), std::string::npos);
      }
      EXPECT_LT(first.size(), 1000u);  // the message quotes a prefix, not the line
      EXPECT_EQ(b["id"], 7);
      EXPECT_FALSE(b.contains("error"));
    }
  }
}

// The usual line shape is read without a DOM; any other shape goes to the
// full reader.  The same grasp written both ways must read and judge alike:
// the variants below carry other root members (which the plain reader skips
// when their values are plain JSON: `concur generate`'s "certified" among
// them) or an escaped id, which only the full reader takes.
TEST(io, the_same_grasp_reads_the_same_whichever_reader_takes_it) {
  std::vector<std::string> lines = {
      good,
      with(R"("mu": 1)", R"("mu": 0.275087669419387950)"),
      with(R"("mu": 1)", R"("mu": "3/7")"),
      with(R"("position": [4,0,0])", R"("position": ["8/2", -0.0, 4.000e0])"),
      with(R"("position": [2,4,0])", R"("position": [2.5e-3, 18446744073709551617, 0.1000000000000000055511151231257827])"),
      with(R"("normal": [0,-1,0]})", R"("normal": [0,-1,0], "mu": 0.5})"),
      with(R"("position": [0,0,0])", "\"position\"\t:\t[ 0 , 0 ,0 ]"),
  };
  std::vector<std::string> certified;  // generate's lines as written, "certified" kept
  for (const concur::grasp& g : concur::generate(concur::generate_kind::near, 20, 5)) {
    auto rec = nlohmann::json::parse(concur::certified_record("near", g));
    certified.push_back(rec.dump());
    rec.erase("certified");
    lines.push_back(rec.dump());
  }
  const std::size_t first_generated = lines.size() - certified.size();
  for (std::size_t li = 0; li < lines.size(); ++li) {
    std::string& line = lines[li];
    // A string id (the plain reader's kind); escaping its first letter sends
    // the line to the full reader.
    const std::string numeric = "\"id\": 7";
    if (const auto p = line.find(numeric); p != std::string::npos) line.replace(p, numeric.size(), R"("id": "near")");
    const std::string id_key = line.find(R"("id": "near")") != std::string::npos ? R"("id": "near")" : R"("id":"near")";
    ASSERT_NE(line.find(id_key), std::string::npos) << line;
    std::string noted = line;
    noted.insert(1, R"("note": null, )");
    // Nested values of every JSON kind, keys repeated only in different objects.
    std::string nested = line;
    nested.insert(nested.size() - 1,
                  R"(, "a": {"a": [1, -0.5e+3, true, false, null, "x y", [], {}], "b": {"a": {"a": 0}}}, "b": [[[[[]]]]])");
    std::string escaped = line;
    escaped.replace(line.find(id_key), id_key.size(), R"("id":"\u006eear")");
    std::vector<std::string> others{noted, nested, escaped};
    if (li >= first_generated) others.push_back(certified[li - first_generated]);
    for (const std::string& other : others) {
      const concur::grasp a = concur::parse_grasp(line), b = concur::parse_grasp(other);
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(a[i].position, b[i].position) << line;
        EXPECT_EQ(a[i].inward_normal, b[i].inward_normal) << line;
        EXPECT_EQ(a.friction_coefficient(i), b.friction_coefficient(i)) << line;
      }
      EXPECT_EQ(concur::read_record(line).id, concur::read_record(other).id);
      bool fa = true, fb = true;
      EXPECT_EQ(concur::judge_line(line, concur::read_options{}, fa), concur::judge_line(other, concur::read_options{}, fb));
      EXPECT_FALSE(fa || fb) << line;
      const concur::read_options as_double{true};
      EXPECT_EQ(concur::judge_line(line, as_double, fa), concur::judge_line(other, as_double, fb));
    }
  }
  // Repeated keys and bad values stay errors that name them, whatever the shape.
  EXPECT_NE(error_of(with(R"("mu": 1)", R"("mu": 1, "mu": 2)")).find("duplicate key \"mu\""), std::string::npos);
  // Other members are JSON all the same: a repeated key at any depth, or any
  // invalid value, makes the line an error (a string id: the lines the plain
  // reader would take).
  const auto noted = [](const std::string& member) {
    const std::string l = with(R"("mu": 1)", R"("mu": 1, )" + member);
    return R"({"id": "g")" + l.substr(l.find(','));
  };
  {
    bool failed = true;
    ASSERT_EQ(nlohmann::json::parse(concur::judge_line(noted(R"("note": [0])"), concur::read_options{}, failed))["id"], "g");
    EXPECT_FALSE(failed);
  }
  for (const char* bad : {R"("note": 1, "note": 2)", R"("note": {"a": 1, "a": 2})", R"("note": [{"b": [{"c": 1, "c": 1}]}])",
                          R"("id": "h", "note": 1)"})
    EXPECT_NE(error_of(noted(bad)).find("duplicate key"), std::string::npos) << bad;
  for (const char* bad : {R"("note": [1,])", R"("note": 01)", R"("note": tru)", R"("note": {"a" 1})", R"("note": [1 2])",
                          R"("note": {"a": 1,})", R"("note": -)", R"("note": "x)", R"("note": nullx)", R"("note": [}])",
                          R"("note": 1.)", R"("note": {1: 2})", R"("note": [1]])"})
    EXPECT_NE(error_of(noted(bad)).find("invalid JSON"), std::string::npos) << bad;
  {  // deeper than the plain reader goes, within the full reader's limit: judged
    bool failed = true;
    const std::string deep = noted(R"("note": )" + std::string(40, '[') + std::string(40, ']'));
    EXPECT_EQ(nlohmann::json::parse(concur::judge_line(deep, concur::read_options{}, failed)).count("error"), 0u);
    EXPECT_FALSE(failed);
  }
  EXPECT_NE(error_of(with(R"("normal": [1,1,0])", R"("normal": [1,1,0], "normal": [1,1,0])")).find("duplicate key"),
            std::string::npos);
  EXPECT_NE(error_of(with(R"("normal": [1,1,0])", R"("normal": [0,0,0])")).find("contacts[0].normal: inward normal"),
            std::string::npos);
  EXPECT_NE(error_of(with(R"("mu": 1)", R"("mu": "1/0")")).find("mu: not a number"), std::string::npos);
  EXPECT_NE(error_of(with(R"("position": [4,0,0])", R"("position": [4,0])")).find("contacts[1].position: expected"),
            std::string::npos);
}

// --as-double reads a decimal without its exact rational when it can
// (std::from_chars, io_read.cpp): every reader must give the double that
// nearest_double gives the exact value (MPFR), on halfway cases and a hair
// either side of them, subnormals, the ends of the range and random texts,
// and fail where that fails.
TEST(io, as_double_rounds_every_decimal_as_the_exact_value_rounds) {
  const concur::read_options as_double{true};
  // The number under test is contact 0's z (any finite value keeps the grasp
  // valid), as a JSON number and as a string, in the plain reader's kind of
  // line and in one only the full reader takes (an escaped id).
  auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    for (const std::string& value : {text, "\"" + text + "\""})
      for (const char* id : {R"("id":"z")", R"("id":"\u007a")"})
        out.push_back(std::string("{") + id + R"(,"mu":"1/2","contacts":[{"position":[0,0,)" + value +
                      R"(],"normal":[1,0,0]},{"position":[1,0,0],"normal":[0,1,0]},{"position":[0,1,0],"normal":[-1,-1,0]}]})");
    return out;
  };
  auto check = [&](const std::string& text, const double* expected_by_hand) {
    std::optional<double> expected;
    try {
      expected = concur::nearest_double(concur::parse_rational(text, "z"), "z");
    } catch (const std::invalid_argument&) {
    }
    if (expected_by_hand) {
      ASSERT_TRUE(expected.has_value()) << text;
      ASSERT_EQ(*expected, *expected_by_hand) << text;
    }
    for (const std::string& line : lines(text)) {
      if (!expected) {
        EXPECT_THROW(concur::parse_grasp(line, as_double), std::invalid_argument) << line;
        continue;
      }
      const concur::grasp g = concur::parse_grasp(line, as_double);
      EXPECT_EQ(g[0].position[2], rational(*expected)) << line;
    }
  };
  const double min_sub = std::numeric_limits<double>::denorm_min(), max = std::numeric_limits<double>::max();
  const double one_up = std::nextafter(1.0, 2.0);
  const std::vector<std::pair<std::string, double>> by_hand = {
      {"0.1", 0.1},
      {"-2.5", -2.5},
      {"9007199254740993", 9007199254740992.0},  // 2^53 + 1: a tie, to even
      {"9007199254740995", 9007199254740996.0},  // 2^53 + 3: a tie, to even (upwards)
      {"1.00000000000000011102230246251565404236316680908203125", 1.0},  // 1 + 2^-53: a tie, to even
      {"1.00000000000000011102230246251565404236316680908203126", one_up},
      {"4.9406564584124654e-324", min_sub},
      {"2.4703282292062328e-324", min_sub},  // just above half the smallest subnormal
      {"2.4703282292062327e-324", 0.0},      // just below: zero
      {"1e-400", 0.0},
      {"1.7976931348623157e308", max},
      {"1.7976931348623158e308", max},  // below max + half an ulp
      {"-0", 0.0},
      {"0e99999", 0.0},
      {"2.2250738585072011e-308", 2.225073858507201e-308},  // the subnormal below DBL_MIN
      {"2.2250738585072012e-308", std::numeric_limits<double>::min()},
  };
  for (const auto& [text, value] : by_hand) check(text, &value);
  // Refused exactly as before: overflow, an exponent beyond +-100000.
  for (const char* text : {"1.7976931348623159e308", "1e309", "-1e400", "1e100001", "0e100001", "1e-100001"}) {
    EXPECT_THROW(concur::nearest_double(concur::parse_rational(text, "z"), "z"), std::invalid_argument) << text;
    check(text, nullptr);
  }
  // Halfway between a double d in [1, 2) and the next, and 10^-60 either
  // side: N / 10^60 for N = M - 1, M, M + 1 (62 characters), M the midpoint's.
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> unit(1.0, 2.0);
  mpz_class ten60;
  mpz_ui_pow_ui(ten60.get_mpz_t(), 10, 60);
  for (int k = 0; k < 300; ++k) {
    const double d = unit(rng), up = std::nextafter(d, 2.0);
    const rational mid = (rational(d) + rational(up)) / 2;
    const mpz_class m = mid.get_num() * (ten60 / mid.get_den());  // exact: 2^54 divides 10^60
    const bool d_even = (static_cast<std::uint64_t>(std::ldexp(d, 52)) & 1) == 0;
    const double below = d, at = d_even ? d : up, above = up;
    const std::array<std::pair<mpz_class, double>, 3> cases = {{{m - 1, below}, {m, at}, {m + 1, above}}};
    for (const auto& [n, value] : cases) {
      std::string digits = n.get_str();  // 61 digits: one before the point
      check(digits.substr(0, 1) + "." + digits.substr(1), &value);
      const double negative = -value;
      check("-" + digits.substr(0, 1) + "." + digits.substr(1), &negative);
    }
  }
  // Random texts: 1 to 25 digits, exponents across the whole range and past it.
  std::uniform_int_distribution<int> length(1, 25), digit(0, 9), exponent(-345, 330), form(0, 2);
  for (int k = 0; k < 3000; ++k) {
    std::string digits;
    for (int i = length(rng); i > 0; --i) digits += static_cast<char>('0' + digit(rng));
    digits[0] = static_cast<char>('1' + digit(rng) % 9);
    std::string text;
    switch (form(rng)) {
      case 0: text = digits.substr(0, 1) + (digits.size() > 1 ? "." + digits.substr(1) : "") + "e" + std::to_string(exponent(rng)); break;
      case 1: text = digits + "E+" + std::to_string(std::abs(exponent(rng))); break;
      default: text = "0." + std::string(static_cast<std::size_t>(k % 30), '0') + digits; break;
    }
    if (k % 2 == 1) text = "-" + text;
    check(text, nullptr);
  }
}

// Generated lines damaged at random inside their "certified" member (which
// the plain reader skips): each judges exactly as the same line with its id
// escaped, which only the full reader takes -- the same verdict or the same
// error message.
TEST(io, damaged_other_members_read_as_the_full_reader_reads_them) {
  std::mt19937_64 rng(41);
  const std::string alphabet = "{}[],:\"0123456789.-+eEtrufalsn x";
  std::uniform_int_distribution<std::size_t> pick_char(0, alphabet.size() - 1), action(0, 2);
  int judged = 0, refused = 0;
  for (const auto kind : {concur::generate_kind::near, concur::generate_kind::degenerate, concur::generate_kind::tangent,
                          concur::generate_kind::fc_tie})
    for (const concur::grasp& g : concur::generate(kind, 40, 9)) {
      const std::string line = concur::certified_record("g", g);
      const std::size_t from = line.find("\"certified\"");
      ASSERT_NE(from, std::string::npos);
      for (int variant = 0; variant < 3; ++variant) {
        std::string damaged = line;
        const int edits = 1 + variant;
        for (int e = 0; e < edits; ++e) {
          std::uniform_int_distribution<std::size_t> where(from + 12, damaged.size() - 2);
          const std::size_t at = where(rng);
          switch (action(rng)) {
            case 0: damaged.erase(at, 1); break;
            case 1: damaged.insert(at, 1, alphabet[pick_char(rng)]); break;
            default: damaged[at] = alphabet[pick_char(rng)]; break;
          }
        }
        std::string escaped = damaged;
        escaped.replace(escaped.find(R"("id":"g")"), 8, R"("id":"\u0067")");
        bool fa = false, fb = false;
        // (The escape moves the columns of an error message by five.)
        const std::regex column("column [0-9]+");
        const std::string a = std::regex_replace(concur::judge_line(damaged, concur::read_options{}, fa), column, "column");
        const std::string b = std::regex_replace(concur::judge_line(escaped, concur::read_options{}, fb), column, "column");
        EXPECT_EQ(a, b) << damaged;
        EXPECT_EQ(fa, fb);
        (fa ? refused : judged) += 1;
      }
    }
  EXPECT_GT(judged, 20);   // damage that leaves valid JSON (a digit for a digit, a space)
  EXPECT_GT(refused, 200);
}

// The lines are written without a JSON tree; their text must be exactly what
// dump() gives for the same values (which a parse and a dump reproduce).
TEST(io, output_lines_are_dumps_own_text) {
  std::vector<std::string> lines = {good, "not json", with(R"("id": 7)", R"("id": "\u00e9\"\\\t")")};
  for (const auto kind : {concur::generate_kind::random, concur::generate_kind::degenerate,
                          concur::generate_kind::near, concur::generate_kind::tangent})
    for (const concur::grasp& g : concur::generate(kind, 10, 3)) {
      auto rec = nlohmann::json::parse(concur::certified_record("g", g));
      rec.erase("certified");
      lines.push_back(rec.dump());
    }
  for (const std::string& line : lines)
    for (const concur::engine e : {concur::engine::exact, concur::engine::float_reference}) {
      concur::judge_options opt;
      opt.engine = e;
      bool failed = false;
      const std::string out = concur::judge_line(line, opt, failed);
      EXPECT_EQ(nlohmann::ordered_json::parse(out).dump(), out);
    }
}

// A thread reads line after line into one grasp (its rationals keep their
// limbs): nothing of a line, read in full or in part, carries over to the
// next.  Each line judged alone in a fresh thread is the reference.
TEST(io, nothing_of_a_line_carries_over_to_the_next) {
  // String ids: the lines the plain reader takes (a numeric id goes to the full reader).
  const auto line = [](const std::string& from, const std::string& to) {
    const std::string l = with(from, to);
    return l.substr(0, l.find("7")) + "\"g\"" + l.substr(l.find("7") + 1);
  };
  const std::string plain = line("\"id\"", "\"id\"");
  const std::string per = line(R"("normal": [1,1,0]})", R"("normal": [1,1,0], "mu": "3/4"})");
  const std::string half = line(R"("mu": 1)", R"("mu": 0.5)");
  // The plain reader fills the grasp, then meets an unknown key at the end
  // and leaves the line to the full reader.
  const std::string unknown = per.substr(0, per.size() - 1) + R"(, "extra": 1})";
  const std::string refused = line(R"("mu": 1)", R"("mu": -1)");  // read whole, refused by the checks
  // (A long decimal that is no double, and far enough from 4 to show in the
  // faithfully rounded vertices.)
  const std::string big = line(R"("position": [4,0,0])", R"("position": [4.10000000000000000000000000001,0,0])");
  const std::vector<std::string> lines{per,   half, unknown, plain, refused, half,
                                       big,   per,  per,     plain, big,     plain};
  ASSERT_EQ(plain.find("{\"id\": \"g\", "), 0u) << plain;
  concur::judge_options o;
  o.settings.boolean_polygon = false;
  std::vector<std::string> alone;
  for (const std::string& l : lines) {
    std::string r;
    std::thread([&] {
      bool failed = false;
      r = concur::judge_line(l, o, failed);
    }).join();
    alone.push_back(r);
  }
  ASSERT_NE(alone[0], alone[3]);  // the per-contact mu shows in the output
  ASSERT_NE(alone[1], alone[3]);
  ASSERT_NE(alone[6], alone[3]);
  EXPECT_NE(alone[4].find("\"error\":\"mu: "), std::string::npos) << alone[4];
  for (int round = 0; round < 2; ++round)
    for (std::size_t k = 0; k < lines.size(); ++k) {
      bool failed = false;
      EXPECT_EQ(concur::judge_line(lines[k], o, failed), alone[k]) << k;
    }
}

// A stream is its lines judged one by one, in order, whatever the threads:
// past the read-ahead window (8 blocks of 32 KiB per thread), with lines cut
// by every block boundary, CRLF and LF line ends, a last line without a line
// end, error and empty lines between certified grasps of every kind.
TEST(io, a_stream_is_its_lines_judged_one_by_one_in_any_thread_count) {
  std::vector<std::string> lines;
  int n = 0;
  for (const auto kind : {concur::generate_kind::random, concur::generate_kind::degenerate,
                          concur::generate_kind::near, concur::generate_kind::tangent})
    for (const concur::grasp& g : concur::generate(kind, 250, 9)) {
      auto rec = nlohmann::json::parse(concur::certified_record("g" + std::to_string(n++), g));
      rec.erase("certified");
      lines.push_back(rec.dump());
      if (n % 97 == 0) lines.push_back("{\"id\": " + std::to_string(n) + ", \"mu\": 1}");
      if (n % 211 == 0) lines.push_back("");
    }
  // A line longer than three blocks (a grasp with spaces inside).
  lines.push_back("{" + std::string(100000, ' ') + lines[5].substr(1));
  bool long_failed = true;
  concur::judge_line(lines.back(), concur::judge_options{}, long_failed);
  ASSERT_FALSE(long_failed);
  constexpr std::size_t block = 32u << 10, past_window = 3 * 8 * block + 50000;
  std::size_t bytes = 0;
  for (const std::string& l : lines) bytes += l.size() + 1;
  while (bytes < past_window) {
    lines.push_back(lines[lines.size() % 1000]);
    bytes += lines.back().size() + 1;
  }
  concur::judge_options o;
  o.settings.boolean_polygon = false;
  o.unique_ids = false;
  std::string input, expected;
  std::size_t errors = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    bool failed = false;
    input += lines[k] + (k % 5 == 0 ? "\r\n" : "\n");  // CRLF on every fifth line
    expected += concur::judge_line(lines[k], o, failed) + "\n";
    errors += failed;
  }
  ASSERT_GT(errors, 10u);
  // The input ending without a line end, and ending exactly at a block's end.
  const std::string unended = input.substr(0, input.size() - 1);
  std::string padded_text = input;
  padded_text.insert(padded_text.size() - 1, block - padded_text.size() % block, ' ');
  const std::string& padded = padded_text;
  ASSERT_EQ(padded.size() % block, 0u);
  const std::string& whole = input;
  for (const std::string* text : {&whole, &unended, &padded})
    for (const unsigned threads : {1u, 2u, 3u}) {
      o.threads = threads;
      std::stringstream in(*text), out;
      EXPECT_EQ(concur::judge_stream(in, out, o), errors) << threads;
      EXPECT_EQ(out.str(), expected) << threads;
    }
}

// A stream buffer over a text that fails (as a disk read does) once `fail_at`
// bytes have been handed out.
class failing_buffer : public std::streambuf {
 public:
  failing_buffer(std::string text, std::size_t fail_at) : text_(std::move(text)), fail_at_(fail_at) {}

 protected:
  int_type underflow() override {
    if (at_ >= fail_at_) throw std::ios_base::failure("device error");
    const std::size_t n = std::min<std::size_t>(4096, fail_at_ - at_);
    setg(&text_[at_], &text_[at_], &text_[at_] + n);
    at_ += n;
    return traits_type::to_int_type(text_[at_ - n]);
  }

 private:
  std::string text_;
  std::size_t fail_at_, at_ = 0;
};

// An input that fails while being read: the lines before the failing read
// are judged and written, whole and in order, then judge_stream says why.
TEST(io, a_read_error_ends_the_stream_after_the_lines_before_it) {
  std::vector<std::string> lines;
  int n = 0;
  for (const concur::grasp& g : concur::generate(concur::generate_kind::random, 600, 3))
    lines.push_back(concur::certified_record("r" + std::to_string(n++), g));
  concur::judge_options o;
  o.settings.boolean_polygon = false;
  std::string input, expected;
  for (const std::string& l : lines) {
    bool failed = false;
    input += l + "\n";
    expected += concur::judge_line(l, o, failed) + "\n";
  }
  const std::size_t fail_at = input.size() * 3 / 4;
  ASSERT_GT(fail_at, std::size_t{100000});  // several blocks of 32 KiB before it
  for (const unsigned threads : {1u, 2u}) {
    o.threads = threads;
    failing_buffer buffer(input, fail_at);
    std::istream in(&buffer);
    std::stringstream out;
    try {
      concur::judge_stream(in, out, o);
      ADD_FAILURE() << "no error for a failing read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("error reading the input: device error"), std::string::npos) << e.what();
    }
    const std::string got = out.str();
    // This buffer, like a pipe, cannot say how much more is ready
    // (showmanyc() is 0): every 4 KiB piece it gives that completes a line
    // ends a block, so the read that fails starts at `fail_at` and every line
    // ending by then was judged and written.
    const std::size_t cut = fail_at;
    std::size_t whole = 0;
    for (std::size_t end = 0, k = 0; k < lines.size() && (end += lines[k].size() + 1) <= cut; ++k) ++whole;
    EXPECT_EQ(static_cast<std::size_t>(std::count(got.begin(), got.end(), '\n')), whole) << threads;
    EXPECT_GT(whole, lines.size() / 2);
    EXPECT_TRUE(got == expected.substr(0, got.size())) << threads;  // whole lines, in order
    EXPECT_TRUE(got.empty() || got.back() == '\n') << threads;
    EXPECT_TRUE(in.bad());
  }
}

// Progress goes to stderr only when asked for (the CLI asks when stderr is a
// terminal), and ends with the count of lines written.
TEST(io, progress_is_reported_only_when_asked_for) {
  std::string input;
  for (int n = 0; n < 40; ++n) input += with(R"("id": 7)", "\"id\": " + std::to_string(n)) + "\n";
  for (const bool progress : {false, true}) {
    concur::judge_options o;
    o.settings.boolean_polygon = false;
    o.threads = 2;
    o.progress = progress;
    std::stringstream in(input), out;
    testing::internal::CaptureStderr();
    EXPECT_EQ(concur::judge_stream(in, out, o), 0u);
    const std::string err = testing::internal::GetCapturedStderr();
    if (!progress) {
      EXPECT_EQ(err, "");
    } else {
      const std::string last = "\rconcur: 40 lines\n";
      ASSERT_GE(err.size(), last.size());
      EXPECT_EQ(err.substr(err.size() - last.size()), last);
    }
  }
}

// Lines beyond judge_options::max_line_bytes are read past, not kept: each is
// one error line giving its exact length (CR before LF not counted), within a
// block, across blocks, last without a line end; every other line is judged
// as judge_line judges it alone.  1, 2 and 3 threads.
TEST(io, lines_beyond_the_limit_are_error_lines_with_their_length) {
  concur::judge_options o;
  o.settings.boolean_polygon = false;
  o.max_line_bytes = 5000;
  o.unique_ids = false;  // the short line repeats
  const std::string short_line = good;
  std::vector<std::pair<std::string, std::string>> lines;  // text, line end
  std::size_t k = 0;
  auto long_line = [&](std::size_t n) {
    std::string l = "{\"id\":\"long" + std::to_string(k++) + "\",\"x\":\"";
    l.append(n - l.size() - 2, 'y');
    return l + "\"}";
  };
  for (const std::size_t n : {std::size_t{5001}, std::size_t{40000}, std::size_t{100000}, std::size_t{70000}}) {
    lines.push_back({short_line, "\n"});
    lines.push_back({long_line(n), k % 2 ? "\r\n" : "\n"});
  }
  lines.push_back({long_line(5000), "\n"});  // at the limit: read and judged (an error of its own)
  lines.push_back({short_line, "\n"});
  lines.push_back({long_line(50000), ""});  // the last line, no line end
  std::string input, expected;
  for (const auto& [text, end] : lines) {
    input += text + end;
    bool failed = false;
    expected += (text.size() > o.max_line_bytes ? "{\"id\":null,\"error\":\"line of " + std::to_string(text.size()) +
                                                      " bytes, longer than the limit of 5000 bytes: not read\"}"
                                                : concur::judge_line(text, o, failed)) +
                "\n";
  }
  for (const unsigned threads : {1u, 2u, 3u}) {
    o.threads = threads;
    std::istringstream in(input);
    std::ostringstream out;
    concur::judge_stream(in, out, o);
    EXPECT_EQ(out.str(), expected) << threads;
  }
}

// Outward normals: the reader negates each normal exactly, so a grasp
// written with outward normals and read with outward_normals is the inward
// grasp, every output byte; and with_normals_reversed is that negation.
TEST(io, outward_normals_are_read_as_their_exact_negation) {
  const std::string inward =
      R"({"id":"t","mu":"3/4","contacts":[{"position":[0,0,0],"normal":["1/3",1,"0.25"]},)"
      R"({"position":[4,0,0],"normal":[-1,1,0],"mu":"1/2"},{"position":[2,4,0],"normal":[0,-1,"1e-30"]}]})";
  const std::string outward =
      R"({"id":"t","mu":"3/4","contacts":[{"position":[0,0,0],"normal":["-1/3",-1,"-0.25"]},)"
      R"({"position":[4,0,0],"normal":[1,-1,0],"mu":"1/2"},{"position":[2,4,0],"normal":[0,1,"-1e-30"]}]})";
  concur::read_options out_opt;
  out_opt.outward_normals = true;
  const concur::grasp a = concur::parse_grasp(inward), b = concur::parse_grasp(outward, out_opt);
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 3; ++d) EXPECT_EQ(a[i].inward_normal[d], b[i].inward_normal[d]) << i << d;
  EXPECT_EQ(a[0].inward_normal[0], q(1, 3));
  const concur::grasp r = concur::with_normals_reversed(a);
  EXPECT_EQ(r[0].inward_normal[0], q(-1, 3));
  EXPECT_EQ(r[2].inward_normal[2], -rational(1, 1) / rational(mpz_class("1" + std::string(30, '0'))));
  EXPECT_EQ(r[1].friction_coefficient, a[1].friction_coefficient);
  const concur::grasp back = concur::with_normals_reversed(r);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(back[i].inward_normal, a[i].inward_normal);
  bool fa = true, fb = true;
  concur::judge_options jo;
  jo.read = out_opt;
  EXPECT_EQ(concur::judge_line(inward, concur::read_options{}, fa), concur::judge_line(outward, jo, fb));
  EXPECT_FALSE(fa);
  EXPECT_FALSE(fb);
  // Both readers (the DOM-free one and the full one: an escaped id) negate.
  const std::string escaped = std::string(outward).replace(outward.find("\"t\""), 3, "\"\\u0074\"");
  const concur::grasp c = concur::parse_grasp(escaped, out_opt);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c[i].inward_normal, a[i].inward_normal);
}

TEST(io, the_boolean_polygon_path_is_the_same_on_any_thread_count) {
  // The default path runs CGAL's sweep, whose kernel keeps one table of
  // double-word balls per thread (src/sweep_kernel.hpp) and falls back to
  // CORE where the balls cannot decide: lines of every kind, near ties above
  // all (where the table and CORE decide most), judged by 1, 2 and 3 threads
  // give what each line gives alone, and (under TSan, scripts/sanitize.sh)
  // no race.
  std::vector<std::string> lines;
  int n = 0;
  for (const auto kind : {concur::generate_kind::near, concur::generate_kind::degenerate,
                          concur::generate_kind::random, concur::generate_kind::tangent, concur::generate_kind::near})
    for (const concur::grasp& g : concur::generate(kind, 12, 11 + n)) {
      auto rec = nlohmann::json::parse(concur::certified_record("b" + std::to_string(n++), g));
      rec.erase("certified");
      lines.push_back(rec.dump());
    }
  concur::judge_options o;
  ASSERT_TRUE(o.settings.boolean_polygon);
  o.unique_ids = false;  // the lines repeat, below
  std::vector<std::string> judged;
  for (const std::string& l : lines) {
    bool failed = true;
    judged.push_back(concur::judge_line(l, o, failed) + "\n");
    EXPECT_FALSE(failed) << l;
  }
  // A thread takes blocks of 32 KiB: eight blocks' worth, so that every
  // thread has lines to judge at once.
  std::string input, expected;
  for (std::size_t k = 0; input.size() < (256u << 10); k = (k + 1) % lines.size()) {
    input += lines[k] + "\n";
    expected += judged[k];
  }
  for (const unsigned threads : {1u, 2u, 3u}) {
    o.threads = threads;
    std::istringstream in(input);
    std::ostringstream out;
    EXPECT_EQ(concur::judge_stream(in, out, o), 0u) << threads;
    EXPECT_EQ(out.str(), expected) << threads;
  }
}

TEST(io, critical_mu_and_profile_lines_are_the_same_on_any_thread_count) {
  // The algebraic kernel (CORE numbers) on several threads at once: the same
  // lines as one thread gives, and (under TSan, scripts/sanitize.sh) no race.
  std::string input;
  int n = 0;
  for (const auto kind : {concur::generate_kind::random, concur::generate_kind::near, concur::generate_kind::degenerate})
    for (const concur::grasp& g : concur::generate(kind, 12, 4)) {
      auto rec = nlohmann::json::parse(concur::certified_record("c" + std::to_string(n++), g));
      rec.erase("certified");
      input += rec.dump() + "\n";
    }
  for (const bool profile : {false, true}) {
    concur::judge_options o;
    o.settings.boolean_polygon = false;
    o.critical_mu = !profile;
    o.profile = profile;
    std::istringstream one_in(input), many_in(input);
    std::ostringstream one, many;
    EXPECT_EQ(concur::judge_stream(one_in, one, o), 0u);
    o.threads = 4;
    EXPECT_EQ(concur::judge_stream(many_in, many, o), 0u);
    const std::string text = one.str();
    EXPECT_EQ(text, many.str());
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), n);
    EXPECT_NE(text.find(profile ? "\"breakpoints\"" : "\"critical_mu\""), std::string::npos);
  }
}
