#include "src/common/last_line.h"

namespace proofline {

std::string last_line(std::string_view text) {
  const std::size_t end = text.find_last_not_of(" \t\r\n");
  if (end == std::string_view::npos) return "";
  const std::size_t newline = text.rfind('\n', end);
  const std::size_t begin = newline == std::string_view::npos ? 0 : newline + 1;
  return std::string(text.substr(begin, end - begin + 1));
}

std::string whole_words(std::string line, std::size_t limit) {
  if (line.size() <= limit) return line;
  std::size_t cut = line.rfind(' ', limit);
  if (cut == std::string::npos || cut == 0) {
    // One long word: cut at a character boundary, never inside a UTF-8 sequence.
    cut = limit;
    while (cut > 0 && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) --cut;
  }
  const std::size_t dropped = line.size() - cut;
  line.resize(cut);
  return line + " ... (" + std::to_string(dropped) + " more bytes)";
}

}  // namespace proofline
