#pragma once
// Text that came from a claim file, an agent or a ledger entry, made safe to show.
// A terminal, a Markdown or HTML page and an SVG plot must never receive from such
// text a control sequence (an OSC 52 clipboard write, a cursor move, a C1 CSI) or a
// bidi control that reorders what a reader sees. The ledger keeps the bytes as they
// were; only what is shown is escaped, here and nowhere else.

#include <ostream>
#include <streambuf>
#include <string>
#include <string_view>

namespace proofline {

enum class Lines {
  kKeep,    // a line feed stays a line feed (multi-line text such as an agent's stderr)
  kEscape,  // a line feed is written "\n": the text cannot start a line of its own
};

/// `text` with every character that could steer a terminal or reorder a line written
/// as a visible escape; every other character, backslash included, is kept:
///   - C0 controls U+0000..U+001F except tab (and line feed with Lines::kKeep): "\r"
///     and "\n" for CR and LF, otherwise "\x1b"; DEL: "\u007f";
///   - C1 controls U+0080..U+009F: "\u009b";
///   - bidi controls U+061C, U+200E, U+200F, U+202A..U+202E, U+2066..U+2069 and the
///     line and paragraph separators U+2028, U+2029: "\u202e";
///   - bytes that are not well-formed UTF-8: "\xff".
/// The escapes are themselves printable ASCII, so visible_text is idempotent, and a
/// "\uXXXX" inside a JSON string means the same character it replaced (JSON text as
/// nlohmann writes it escapes C0 itself, so it stays valid JSON after this).
std::string visible_text(std::string_view text, Lines lines = Lines::kEscape);

/// Whether visible_text(text, lines) would change `text`.
bool needs_escaping(std::string_view text, Lines lines = Lines::kEscape);

/// A stream buffer that passes everything written to it on to `target` through
/// visible_text(..., Lines::kKeep). A UTF-8 sequence split across writes is held
/// until it completes (or until the buffer is destroyed). `proofline` installs one
/// under std::cout and std::cerr, so no command can print a control sequence.
class VisibleTextBuffer : public std::streambuf {
 public:
  explicit VisibleTextBuffer(std::streambuf* target) : target_(target) {}
  ~VisibleTextBuffer() override;
  VisibleTextBuffer(const VisibleTextBuffer&) = delete;
  VisibleTextBuffer& operator=(const VisibleTextBuffer&) = delete;

 protected:
  int_type overflow(int_type c) override;
  std::streamsize xsputn(const char* data, std::streamsize size) override;
  int sync() override;

 private:
  void write_complete(bool everything);
  std::streambuf* target_;
  std::string pending_;
};

/// Installs a VisibleTextBuffer under `stream` for the lifetime of this object.
class VisibleTextGuard {
 public:
  explicit VisibleTextGuard(std::ostream& stream);
  ~VisibleTextGuard();
  VisibleTextGuard(const VisibleTextGuard&) = delete;
  VisibleTextGuard& operator=(const VisibleTextGuard&) = delete;

 private:
  std::ostream& stream_;
  std::streambuf* original_;
  VisibleTextBuffer buffer_;
};

}  // namespace proofline
