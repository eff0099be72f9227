#pragma once
// The last line of a program's output, for one-line diagnostics ("...; stderr: LINE").

#include <string>
#include <string_view>

namespace proofline {

/// The last line of `text` that holds more than white space, without its trailing
/// white space (" \t\r\n"); "" when there is none. Leading white space of the line is
/// kept: it may be part of what the program said.
std::string last_line(std::string_view text);

/// `line` whole when it has at most `limit` bytes. Otherwise its longest prefix of
/// at most `limit` bytes that ends before a space (never inside a word or a UTF-8
/// character), followed by " ... (N more bytes)", so a reason says it was shortened
/// and by how much. Reasons keep the agent's whole last line up to the stderr tail
/// the runner kept (4 KiB); this bounds only output read from elsewhere.
std::string whole_words(std::string line, std::size_t limit);

}  // namespace proofline
