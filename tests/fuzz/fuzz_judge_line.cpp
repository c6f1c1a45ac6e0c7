// libFuzzer harness: arbitrary bytes through the JSON Lines reader and judge.
// Every line must give exactly one output line that is valid JSON with the id
// or an error; nothing may crash, leak or hang.
#include <concur/io.hpp>

#include "json_line.hpp"  // the library's strict reader: output ids may be 1e400 (RFC 8259, beyond nlohmann's doubles)

#include <cstdint>
#include <stdexcept>
#include <cstdlib>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  std::ostringstream out;
  concur::judge_stream(in, out, concur::read_options{size % 2 == 1});
  // N lines in, N lines out, each valid JSON.
  std::size_t lines_in = 0;
  {
    std::istringstream count(text);
    std::string l;
    while (std::getline(count, l)) ++lines_in;
  }
  std::istringstream res(out.str());
  std::string l;
  std::size_t lines_out = 0;
  while (std::getline(res, l)) {
    ++lines_out;
    try {
      const concur::detail::json_line j = concur::detail::parse_json_line(l, {});
      if (!j.dom.is_object() || j.id.empty()) std::abort();
    } catch (const std::invalid_argument&) {
      std::abort();  // not one valid JSON object
    }
  }
  if (lines_in != lines_out) std::abort();
  return 0;
}
