#include "src/common/json_members.h"

#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

namespace proofline {
namespace {

using nlohmann::json;

class MemberReader final : public json::json_sax_t {
 public:
  using Member = std::function<bool(const std::string&, json&&)>;
  explicit MemberReader(const Member& member) : member_(member) {}

  bool whole(bool parsed) const { return parsed && closed_ && !failed_; }

  bool null() override {
    return value([](Builder& b) { return b.null(); });
  }
  bool boolean(bool v) override {
    return value([&](Builder& b) { return b.boolean(v); });
  }
  bool number_integer(number_integer_t v) override {
    return value([&](Builder& b) { return b.number_integer(v); });
  }
  bool number_unsigned(number_unsigned_t v) override {
    return value([&](Builder& b) { return b.number_unsigned(v); });
  }
  bool number_float(number_float_t v, const string_t& text) override {
    return value([&](Builder& b) { return b.number_float(v, text); });
  }
  bool string(string_t& v) override {
    return value([&](Builder& b) { return b.string(v); });
  }
  bool binary(binary_t&) override { return fail(); }
  bool start_object(std::size_t size) override {
    if (!open_ && !builder_) {  // the object itself
      if (closed_) return fail();
      open_ = true;
      return true;
    }
    return open([&](Builder& b) { return b.start_object(size); });
  }
  bool key(string_t& name) override {
    if (builder_) return builder_->key(name) || fail();
    if (std::find(keys_.begin(), keys_.end(), name) != keys_.end()) return fail();
    keys_.push_back(name);
    key_ = name;
    value_ = json();
    builder_.emplace(value_, /*allow_exceptions=*/false);
    return true;
  }
  bool end_object() override {
    if (!builder_) {
      open_ = false;
      closed_ = true;
      return true;
    }
    return close([](Builder& b) { return b.end_object(); });
  }
  bool start_array(std::size_t size) override {
    return open([&](Builder& b) { return b.start_array(size); });
  }
  bool end_array() override {
    return close([](Builder& b) { return b.end_array(); });
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return fail();
  }

 private:
  using Builder = nlohmann::detail::json_sax_dom_parser<json>;

  bool fail() {
    failed_ = true;
    return false;
  }
  // A scalar: the member's whole value, or part of one being built.
  template <typename Event>
  bool value(Event&& event) {
    if (!builder_) return fail();  // a scalar where the object should be
    if (!event(*builder_) || builder_->is_errored()) return fail();
    return depth_ == 0 ? deliver() : true;
  }
  template <typename Event>
  bool open(Event&& event) {
    if (!builder_) return fail();  // an array where the object should be
    ++depth_;
    return (event(*builder_) && !builder_->is_errored()) || fail();
  }
  template <typename Event>
  bool close(Event&& event) {
    if (!builder_ || !event(*builder_) || builder_->is_errored()) return fail();
    return --depth_ == 0 ? deliver() : true;
  }
  bool deliver() {
    builder_.reset();
    return member_(key_, std::move(value_)) || fail();
  }

  const Member& member_;
  bool open_ = false;    // inside the object
  bool closed_ = false;  // the object was closed
  bool failed_ = false;
  std::vector<std::string> keys_;  // the members read so far
  std::string key_;                // whose value is being built
  json value_;
  std::optional<Builder> builder_;  // while a member's value is read
  int depth_ = 0;                   // containers open in it
};

}  // namespace

bool for_each_member(std::string_view text,
                     const std::function<bool(const std::string& key, json&& value)>& member) {
  MemberReader reader(member);
  const bool parsed = json::sax_parse(text.begin(), text.end(), &reader);
  return reader.whole(parsed);
}

}  // namespace proofline
