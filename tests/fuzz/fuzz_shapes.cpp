// libFuzzer harness: the shapes hostile lines take (the reliability issue's
// round two).  The input's bytes choose a grasp line's shape: how deep its id
// is nested, the id's form (numbers beyond binary64, long integers, -0,
// escaped strings, objects with keys in any order), how many keys an ignored
// field has, and a decimal exponent for each of the 19 numbers (mixed widely).
// The harness knows what each line must give and aborts otherwise:
//  * exactly one output line, a JSON object with an id;
//  * nested deeper than 64: the nesting error, id null;
//  * a number beyond 1536 bits: an error naming that limit, the id echoed;
//  * otherwise the line is judged, and the id comes back as written.
#include <concur/io.hpp>

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "json_line.hpp"

namespace {

struct bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  unsigned next() { return at < size ? data[at++] : 0u; }
};

// The paper's ellipsoid configuration (a): contacts 1..3 (exact decimals).
const char* const numbers[19] = {"1.2", "0.2", "0", "-0.8", "1.3", "0", "-0.1", "-1.5", "0", "-0.9396926",
                                 "-0.3420201", "0", "0.5", "-0.8660254", "0", "0.3", "0.95", "0", "0.5"};

/// An id of one of seven forms; `depth` is set to its own nesting.
std::string id_core(bytes& b, unsigned& depth) {
  const unsigned form = b.next() % 7;
  depth = form == 5 ? 2 : form == 6 ? 1 : 0;
  switch (form) {
    case 0: return "\"s" + std::to_string(b.next()) + "\"";
    case 1: return "1e" + std::to_string(300 + 10 * b.next());  // beyond binary64 from 1e309
    case 2: return std::string(1 + b.next() * 2, '7');            // long integers
    case 3: return b.next() % 2 ? "-0" : "0";
    case 4: return "\"\\u00e9\\n" + std::to_string(b.next()) + "\"";
    case 5: return "{\"b\":" + std::to_string(b.next()) + ",\"a\":[1.50,-0.0]}";
    default: return "[" + std::to_string(b.next()) + ".0e-" + std::to_string(b.next()) + "]";
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bytes b{data, size};
  const unsigned wrap = b.next() % 80;  // id nesting: up to 79 levels around its own
  unsigned own = 0;
  const std::string core = id_core(b, own);
  const std::string id = std::string(wrap, '[') + core + std::string(wrap, ']');
  const unsigned depth = 1 + wrap + own;  // with the root object; the limit is 64
  const unsigned keys = (b.next() << 4) % 8000;  // keys in an ignored field
  std::string line = "{\"id\":" + id + ",\"junk\":{";
  for (unsigned k = 0; k < keys; ++k) line += (k ? ",\"k" : "\"k") + std::to_string(k) + "\":" + std::to_string(k);
  line += "},\"mu\":";
  // 2^1536 ~ 10^462.4 and the numbers have at most 8 significant digits: a
  // non-zero one with |e| >= 480 surely needs more bits, |e| <= 450 surely not.
  bool too_big = false, unsure = false;
  std::string nums[19];
  for (int k = 0; k < 19; ++k) {
    const int e = static_cast<int>(static_cast<std::int8_t>(b.next())) * 8;  // -1024..1016
    nums[k] = e == 0 ? numbers[k] : std::string(numbers[k]) + "e" + std::to_string(e);
    if (std::string(numbers[k]) == "0") continue;
    too_big = too_big || e >= 480 || e <= -480;
    unsure = unsure || (std::abs(e) > 450 && std::abs(e) < 480);
  }
  line += nums[18] + ",\"contacts\":[";
  for (int i = 0; i < 3; ++i)
    line += std::string(i ? "," : "") + "{\"position\":[" + nums[3 * i] + "," + nums[3 * i + 1] + "," + nums[3 * i + 2] +
            "],\"normal\":[" + nums[9 + 3 * i] + "," + nums[10 + 3 * i] + "," + nums[11 + 3 * i] + "]}";
  line += "]}";

  bool failed = false;
  const std::string out = concur::judge_line(line, concur::read_options{}, failed);
  if (out.find('\n') != std::string::npos) std::abort();
  concur::detail::json_line j;
  try {
    j = concur::detail::parse_json_line(out, {});
  } catch (const std::invalid_argument&) {
    std::abort();  // not valid JSON
  }
  if (!j.dom.is_object() || j.id.empty()) std::abort();
  if (depth > 64) {
    if (j.id != "null" || out.find("nested deeper than 64 levels") == std::string::npos) std::abort();
    return 0;
  }
  if (j.id != concur::detail::canonical_id(id)) std::abort();  // echoed as written
  const bool limit = out.find("bits per number") != std::string::npos;
  if (too_big && !limit) std::abort();
  if (!too_big && !unsure && limit) std::abort();
  return 0;
}
