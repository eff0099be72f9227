#pragma once
// The last line of a program's output, for one-line diagnostics ("...; stderr: LINE").

#include <string>
#include <string_view>

namespace proofline {

/// The last line of `text` that holds more than white space, without its trailing
/// white space (" \t\r\n"); "" when there is none. Leading white space of the line is
/// kept: it may be part of what the program said.
std::string last_line(std::string_view text);

}  // namespace proofline
