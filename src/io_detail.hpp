#pragma once
// The seams between the JSON Lines reader (io_read.cpp), writer
// (io_write.cpp) and the stream (io_stream.cpp).

#include <string>
#include <string_view>

#include "concur/io.hpp"

namespace concur::detail {

/// The end of the line text[from, to) once the one '\r' before its '\n' is
/// dropped: how every reader splits lines (read_line, judge_stream).
inline std::size_t line_end(std::string_view text, std::size_t from, std::size_t to) {
  return to > from && text[to - 1] == '\r' ? to - 1 : to;
}

/// Reads one grasp line into `g` (a blank grasp, see grasp_access, or one
/// read into before: every field is set anew): the reader for the usual
/// shape of a line first, the full reader when it gives up.  `id` becomes the
/// id's canonical JSON text (docs/cli.md), "null" when absent or unreadable.
/// @throws std::invalid_argument naming the field, `id` already set.
void read_grasp(std::string_view line, const read_options& options, grasp& g, std::string& id);

/// Appends {"id":<id>,<the judgment's fields>} (no newline).
void append_judgment(std::string& out, std::string_view id, const judge_result& r);
/// Appends {"id":<id>,"error":<message as a JSON string>} (no newline).
void append_error(std::string& out, std::string_view id, const std::string& message);

}  // namespace concur::detail
