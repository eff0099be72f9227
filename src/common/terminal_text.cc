#include "src/common/terminal_text.h"

#include <cstdio>

namespace proofline {
namespace {

// The code point of the well-formed UTF-8 sequence at text[i], and its length; a
// length of 0 means the byte at i starts no well-formed sequence. With `partial`,
// a sequence cut off by the end of `text` that could still complete gives -1.
struct Decoded {
  char32_t code = 0;
  int length = 0;
};

Decoded decode(std::string_view text, std::size_t i, bool partial) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return {lead, 1};
  int length = 0;
  char32_t code = 0;
  char32_t minimum = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2, code = lead & 0x1F, minimum = 0x80;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3, code = lead & 0x0F, minimum = 0x800;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4, code = lead & 0x07, minimum = 0x10000;
  } else {
    return {};
  }
  for (int k = 1; k < length; ++k) {
    if (i + k >= text.size()) return {0, partial ? -1 : 0};
    const unsigned char next = byte(i + k);
    if ((next & 0xC0) != 0x80) return {};
    code = (code << 6) | (next & 0x3F);
    // Reject overlong forms and surrogates as soon as the second byte tells.
    if (k == 1 && length == 3 && ((lead == 0xE0 && next < 0xA0) || (lead == 0xED && next >= 0xA0)))
      return {};
    if (k == 1 && length == 4 && ((lead == 0xF0 && next < 0x90) || (lead == 0xF4 && next >= 0x90)))
      return {};
  }
  if (code < minimum) return {};
  return {code, length};
}

bool hidden_format_character(char32_t code) {
  return (code >= 0x80 && code <= 0x9F) || code == 0x061C || code == 0x200E || code == 0x200F ||
         (code >= 0x202A && code <= 0x202E) || (code >= 0x2066 && code <= 0x2069) ||
         code == 0x2028 || code == 0x2029;
}

std::string hex_escape(const char* form, unsigned value) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, form, value);
  return buffer;
}

// Appends the visible form of text[i...] to `out` (when not null) and returns how
// many bytes it consumed; 0 when `partial` and text ends inside a sequence.
std::size_t escape_one(std::string_view text, std::size_t i, Lines lines, bool partial,
                       std::string* out, bool* changed) {
  const unsigned char c = static_cast<unsigned char>(text[i]);
  if (c < 0x80) {
    const bool keep = (c >= 0x20 && c != 0x7F) || c == '\t' || (c == '\n' && lines == Lines::kKeep);
    if (keep) {
      if (out) out->push_back(static_cast<char>(c));
      return 1;
    }
    *changed = true;
    if (out) {
      // DEL as "\u007f": nlohmann writes it raw in JSON, where this escape means it.
      *out += c == '\n'   ? "\\n"
              : c == '\r' ? "\\r"
              : c == 0x7F ? "\\u007f"
                          : hex_escape("\\x%02x", c);
    }
    return 1;
  }
  const Decoded decoded = decode(text, i, partial);
  if (decoded.length < 0) return 0;
  if (decoded.length == 0) {
    *changed = true;
    if (out) *out += hex_escape("\\x%02x", c);
    return 1;
  }
  if (hidden_format_character(decoded.code)) {
    *changed = true;
    if (out) *out += hex_escape("\\u%04x", static_cast<unsigned>(decoded.code));
  } else if (out) {
    out->append(text.substr(i, static_cast<std::size_t>(decoded.length)));
  }
  return static_cast<std::size_t>(decoded.length);
}

}  // namespace

std::string visible_text(std::string_view text, Lines lines) {
  std::string out;
  out.reserve(text.size());
  bool changed = false;
  for (std::size_t i = 0; i < text.size();) {
    i += escape_one(text, i, lines, /*partial=*/false, &out, &changed);
  }
  return out;
}

bool needs_escaping(std::string_view text, Lines lines) {
  bool changed = false;
  for (std::size_t i = 0; i < text.size() && !changed;) {
    i += escape_one(text, i, lines, /*partial=*/false, nullptr, &changed);
  }
  return changed;
}

VisibleTextBuffer::~VisibleTextBuffer() { write_complete(/*everything=*/true); }

void VisibleTextBuffer::write_complete(bool everything) {
  std::string out;
  bool changed = false;
  std::size_t i = 0;
  while (i < pending_.size()) {
    const std::size_t used = escape_one(pending_, i, Lines::kKeep, !everything, &out, &changed);
    if (used == 0) break;  // a sequence still arriving
    i += used;
  }
  pending_.erase(0, i);
  if (!out.empty()) target_->sputn(out.data(), static_cast<std::streamsize>(out.size()));
}

VisibleTextBuffer::int_type VisibleTextBuffer::overflow(int_type c) {
  if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
  pending_.push_back(traits_type::to_char_type(c));
  if (pending_.size() >= 4096 || pending_.back() == '\n') write_complete(false);
  return c;
}

std::streamsize VisibleTextBuffer::xsputn(const char* data, std::streamsize size) {
  pending_.append(data, static_cast<std::size_t>(size));
  write_complete(false);
  return size;
}

int VisibleTextBuffer::sync() {
  write_complete(false);
  return target_->pubsync();
}

VisibleTextGuard::VisibleTextGuard(std::ostream& stream)
    : stream_(stream), original_(stream.rdbuf()), buffer_(original_) {
  stream_.rdbuf(&buffer_);
}

VisibleTextGuard::~VisibleTextGuard() {
  stream_.flush();
  stream_.rdbuf(original_);
}

}  // namespace proofline
