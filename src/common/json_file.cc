#include "src/common/json_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <sstream>
#include <vector>

#include "src/common/error.h"
#include "src/common/json_reader.h"

namespace proofline {
namespace {

struct Position {
  std::size_t line = 1;
  std::size_t column = 1;
};

// nlohmann reports the byte count read when the error was detected; turn it into
// the line and column of the offending character.
Position position_of(std::string_view text, std::size_t byte) {
  Position position;
  const std::size_t end = byte == 0 ? 0 : std::min(byte - 1, text.size());
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++position.line;
      position.column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      ++position.column;  // count code points, not UTF-8 continuation bytes
    }
  }
  return position;
}

std::string describe_found(std::string_view text, std::size_t byte) {
  if (byte == 0 || byte > text.size()) return "end of input";
  const unsigned char c = static_cast<unsigned char>(text[byte - 1]);
  if (c == '\n') return "end of line";
  if (c < 0x20 || c >= 0x7f) {
    char code[8];
    std::snprintf(code, sizeof code, "0x%02x", c);
    return std::string("byte ") + code;
  }
  return std::string("'") + static_cast<char>(c) + "'";
}

// "syntax error while parsing object - unexpected ... ; expected '}'" -> the useful part.
std::string expectation_from(const std::string& what) {
  // nlohmann says "...: syntax error while parsing object - unexpected '}'; expected
  // string literal": the part after "; expected " is what a person needs (the word
  // "unexpected" itself contains "expected ", so search for the separator first).
  const std::size_t separator = what.find("; expected ");
  if (separator != std::string::npos) return what.substr(separator + 2);
  const std::size_t expected = what.find(" expected ");
  if (expected != std::string::npos) return what.substr(expected + 1);
  const std::size_t dash = what.find(" - ");
  return dash == std::string::npos ? what : what.substr(dash + 3);
}

// The bounds checks as a SAX pass before the document is built: depth, duplicate
// keys and out-of-range numbers are found without building a tree that could
// itself be the problem. A syntax error ends the pass quietly; json::parse reports it.
class BoundsCheck final : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit BoundsCheck(const JsonLimits& limits) : limits_(limits) {}

  const std::string& failure() const { return failure_; }

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t number, const string_t& text) override {
    if (!std::isfinite(number)) {
      return fail(path() +
                  ": expected a number within the range of a double (about 1.8e308), "
                  "found " +
                  (text.size() > 40 ? text.substr(0, 40) + "..." : text));
    }
    return value();
  }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(true); }
  bool key(string_t& key) override {
    Frame& frame = frames_.back();
    if (!frame.keys.insert(key).second) {
      return fail(path(/*with_current_key=*/false) +
                  ": expected each key once in an object, found " + nlohmann::json(key).dump() +
                  " again (a reader would see one value and the program another)");
    }
    frame.key = key;
    frame.has_key = true;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_array() override { return close(); }
  // nlohmann reports a number that overflows a double (406) as a parse error of
  // its own; any other is a syntax error, left to json::parse to report.
  bool parse_error(std::size_t, const std::string& token,
                   const nlohmann::detail::exception& error) override {
    if (error.id == 406) return number_float(HUGE_VAL, token);
    return false;
  }

 private:
  struct Frame {
    bool object = false;
    std::size_t index = 0;  // next element of an array
    std::string key;        // current member of an object
    bool has_key = false;   // whether `key` is set (a key may be "")
    std::set<std::string> keys;
  };

  bool fail(std::string message) {
    failure_ = std::move(message);
    return false;
  }
  // A scalar or a finished container takes the next position in its parent.
  bool value() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }
  bool open(bool object) {
    if (frames_.size() >= limits_.max_depth) {
      return fail(path() + ": expected at most " + std::to_string(limits_.max_depth) +
                  " levels of nested arrays and objects, found deeper nesting");
    }
    frames_.push_back(Frame{object, 0, "", false, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return value();
  }
  // The JSON path of the value being read; with_current_key false: of the object
  // whose key is being read.
  // An object's frame holds no key before its first member.
  std::string path(bool with_current_key = true) const {
    JsonPath path;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& frame = frames_[i];
      if (frame.object) {
        const bool innermost = i + 1 == frames_.size();
        if (frame.has_key && (with_current_key || !innermost)) path = path.key(frame.key);
      } else {
        path = path.index(frame.index);
      }
    }
    return path.text();
  }

  const JsonLimits& limits_;
  std::vector<Frame> frames_;
  std::string failure_;
};

// The parser's events checked one by one against an expected document: each value
// must be the next one `expected` holds, of the same JSON type (integers signed or
// unsigned as the parser types them, doubles bit for bit), each object's keys once
// and all of them, nested no deeper than BoundsCheck allows.
class DocumentMatch final : public nlohmann::json_sax<nlohmann::json> {
 public:
  DocumentMatch(const nlohmann::json& expected, const JsonLimits& limits)
      : expected_(expected), limits_(limits) {}

  /// Whether the whole text was the expected document (sax_parse returned true).
  bool matched(bool parsed) const { return parsed && root_taken_ && frames_.empty(); }

  bool null() override {
    const nlohmann::json* want = take();
    return want != nullptr && want->is_null();
  }
  bool boolean(bool value) override {
    const nlohmann::json* want = take();
    return want != nullptr && want->is_boolean() && want->get<bool>() == value;
  }
  bool number_integer(number_integer_t value) override {
    const nlohmann::json* want = take();
    return want != nullptr && want->type() == nlohmann::json::value_t::number_integer &&
           want->get<number_integer_t>() == value;
  }
  bool number_unsigned(number_unsigned_t value) override {
    const nlohmann::json* want = take();
    return want != nullptr && want->type() == nlohmann::json::value_t::number_unsigned &&
           want->get<number_unsigned_t>() == value;
  }
  bool number_float(number_float_t value, const string_t&) override {
    const nlohmann::json* want = take();
    if (want == nullptr || !std::isfinite(value) || !want->is_number_float()) return false;
    const double expected = want->get<double>();
    return std::memcmp(&expected, &value, sizeof value) == 0;
  }
  bool string(string_t& value) override {
    const nlohmann::json* want = take();
    return want != nullptr && want->is_string() &&
           want->get_ref<const nlohmann::json::string_t&>() == value;
  }
  bool binary(binary_t&) override { return false; }
  bool start_object(std::size_t) override {
    const nlohmann::json* want = take();
    if (want == nullptr || !want->is_object() || frames_.size() >= limits_.max_depth) return false;
    frames_.push_back(Frame{want, true, 0, nullptr, seen_.size()});
    return true;
  }
  bool key(string_t& key) override {
    Frame& frame = frames_.back();
    const auto& members = frame.container->get_ref<const nlohmann::json::object_t&>();
    const auto member = members.find(key);
    if (member == members.end()) return false;
    frame.pending = &member->second;
    seen_.push_back(frame.pending);
    return true;
  }
  bool end_object() override {
    const Frame& frame = frames_.back();
    // Every member once: as many keys as members, none of them twice.
    const auto first = seen_.begin() + static_cast<std::ptrdiff_t>(frame.seen_from);
    if (static_cast<std::size_t>(seen_.end() - first) != frame.container->size()) return false;
    std::sort(first, seen_.end());
    if (std::adjacent_find(first, seen_.end()) != seen_.end()) return false;
    seen_.resize(frame.seen_from);
    frames_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override {
    const nlohmann::json* want = take();
    if (want == nullptr || !want->is_array() || frames_.size() >= limits_.max_depth) return false;
    frames_.push_back(Frame{want, false, 0, nullptr, seen_.size()});
    return true;
  }
  bool end_array() override {
    const Frame& frame = frames_.back();
    if (frame.index != frame.container->size()) return false;
    frames_.pop_back();
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  struct Frame {
    const nlohmann::json* container;
    bool object;
    std::size_t index;              // an array's next element
    const nlohmann::json* pending;  // an object's member whose key was just read
    std::size_t seen_from;          // where this object's members start in seen_
  };

  // The expected value the next event must be, or null when there is none.
  const nlohmann::json* take() {
    if (frames_.empty()) {
      if (root_taken_) return nullptr;
      root_taken_ = true;
      return &expected_;
    }
    Frame& frame = frames_.back();
    if (frame.object) {
      const nlohmann::json* value = frame.pending;
      frame.pending = nullptr;
      return value;
    }
    const auto& elements = frame.container->get_ref<const nlohmann::json::array_t&>();
    return frame.index < elements.size() ? &elements[frame.index++] : nullptr;
  }

  const nlohmann::json& expected_;
  const JsonLimits& limits_;
  bool root_taken_ = false;
  std::vector<Frame> frames_;
  std::vector<const nlohmann::json*> seen_;
};

}  // namespace

bool json_text_is(std::string_view text, const nlohmann::json& expected, const JsonLimits& limits) {
  DocumentMatch match(expected, limits);
  const bool parsed = nlohmann::json::sax_parse(text.begin(), text.end(), &match);
  return match.matched(parsed);
}

nlohmann::json parse_json_text(std::string_view text, const std::string& origin,
                               const JsonLimits& limits) {
  BoundsCheck check(limits);
  nlohmann::json::sax_parse(text.begin(), text.end(), &check);
  if (!check.failure().empty()) throw InputError(origin + ": " + check.failure());
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& error) {
    const Position at = position_of(text, error.byte);
    std::string expectation = expectation_from(error.what());
    std::ostringstream message;
    message << origin << ":" << at.line << ":" << at.column << ": " << expectation << ", found "
            << describe_found(text, error.byte);
    throw InputError(message.str());
  } catch (const nlohmann::json::exception& error) {
    throw InputError(origin + ": " + error.what());  // whatever else the parser throws
  }
}

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw_os_error(path + ": cannot open", errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) throw_os_error(path + ": cannot stat", errno);
  if (!S_ISREG(info.st_mode)) {
    throw InputError(path + ": expected a regular file, found " +
                     (S_ISDIR(info.st_mode)    ? "a directory"
                      : S_ISFIFO(info.st_mode) ? "a FIFO"
                      : S_ISCHR(info.st_mode)  ? "a character device"
                      : S_ISSOCK(info.st_mode) ? "a socket"
                                               : "not a regular file"));
  }
  if (static_cast<std::uint64_t>(info.st_size) > max_bytes) {
    throw InputError(path + ": expected at most " + std::to_string(max_bytes) + " bytes, found " +
                     std::to_string(info.st_size));
  }
  std::string contents;
  char buffer[65536];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw_os_error(path + ": read error", errno);
    if (got == 0) break;
    // The file may grow after fstat: the bound holds for what is read, too.
    if (contents.size() + static_cast<std::size_t>(got) > max_bytes) {
      throw InputError(path + ": expected at most " + std::to_string(max_bytes) +
                       " bytes, found more");
    }
    contents.append(buffer, static_cast<std::size_t>(got));
  }
  return contents;
}

nlohmann::json read_json_file(const std::string& path, std::size_t max_bytes,
                              const JsonLimits& limits) {
  return parse_json_text(read_text_file(path, max_bytes), path, limits);
}

std::string json_type_phrase(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "an array";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return "an integer";
    case nlohmann::json::value_t::number_float:
      return "a number";
    default:
      return "a value";
  }
}

}  // namespace proofline
