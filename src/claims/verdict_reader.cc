#include "src/claims/verdict_reader.h"

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>

namespace proofline::claims {
namespace {

using nlohmann::json;

// How a member's value is read: a string moved into its field, an int, a known
// name, a boolean or null, an unsigned integer or null, or any JSON value (built by
// nlohmann's own DOM builder, then converted as verdict_record_from converts it).
enum class Kind { kString, kInt, kRole, kVerdict, kOptionalBool, kOptionalUnsigned, kJson };

// The members of VerdictRecord (and, for the provenance, of Provenance).
enum class Field {
  kClaimHash,
  kClaimVersion,
  kRole,
  kRosterIndex,
  kAgent,
  kParams,
  kInputsKey,
  kVerdict,
  kReason,
  kLets,
  kMetrics,
  kVariants,
  kChecks,
  kRefutesIf,
  kWithinResolution,
  kRefutesIfWithinResolution,
  kNotes,
  kProvenance,
  kRerunOf,
  // Provenance's
  kAgentPath,
  kAgentSha256,
  kAgentName,
  kAgentVersion,
  kModelPath,
  kModelSha256,
  kProjectCommit,
  kClaimCommit,
  kHost,
  kStartTime,
  kEndTime,
  kExitStatus,
  kStderrTail,
  kJobSha256,
  kConfinement,
  kComputingPath,
  kCount
};

struct Member {
  std::string_view name;
  Field field;
  Kind kind;
};

constexpr Member kRecordMembers[] = {
    {"claim_hash", Field::kClaimHash, Kind::kString},
    {"claim_version", Field::kClaimVersion, Kind::kInt},
    {"role", Field::kRole, Kind::kRole},
    {"roster_index", Field::kRosterIndex, Kind::kInt},
    {"agent", Field::kAgent, Kind::kString},
    {"params", Field::kParams, Kind::kJson},
    {"inputs_key", Field::kInputsKey, Kind::kString},
    {"verdict", Field::kVerdict, Kind::kVerdict},
    {"reason", Field::kReason, Kind::kString},
    {"lets", Field::kLets, Kind::kJson},
    {"metrics", Field::kMetrics, Kind::kJson},
    {"variants", Field::kVariants, Kind::kJson},
    {"checks", Field::kChecks, Kind::kJson},
    {"refutes_if", Field::kRefutesIf, Kind::kOptionalBool},
    {"within_resolution", Field::kWithinResolution, Kind::kJson},
    {"refutes_if_within_resolution", Field::kRefutesIfWithinResolution, Kind::kJson},
    {"notes", Field::kNotes, Kind::kJson},
    {"provenance", Field::kProvenance, Kind::kJson},  // an object: read member by member
    {"rerun_of", Field::kRerunOf, Kind::kOptionalUnsigned},
};

constexpr Member kProvenanceMembers[] = {
    {"agent_path", Field::kAgentPath, Kind::kString},
    {"agent_sha256", Field::kAgentSha256, Kind::kString},
    {"agent_name", Field::kAgentName, Kind::kString},
    {"agent_version", Field::kAgentVersion, Kind::kString},
    {"model_path", Field::kModelPath, Kind::kString},
    {"model_sha256", Field::kModelSha256, Kind::kString},
    {"project_commit", Field::kProjectCommit, Kind::kString},
    {"claim_commit", Field::kClaimCommit, Kind::kString},
    {"host", Field::kHost, Kind::kString},
    {"start_time", Field::kStartTime, Kind::kString},
    {"end_time", Field::kEndTime, Kind::kString},
    {"exit_status", Field::kExitStatus, Kind::kInt},
    {"stderr_tail", Field::kStderrTail, Kind::kString},
    {"job_sha256", Field::kJobSha256, Kind::kString},
    {"confinement", Field::kConfinement, Kind::kJson},
    {"computing_path", Field::kComputingPath, Kind::kJson},
};

template <std::size_t N>
const Member* member_named(const Member (&members)[N], std::string_view name) {
  for (const Member& member : members) {
    if (name.size() == member.name.size() && name == member.name) return &member;
  }
  return nullptr;
}

class PlainVerdictReader final : public json::json_sax_t {
 public:
  /// Whether the text was one plain payload, read whole.
  bool plain(bool parsed) const { return parsed && !odd_ && finished_; }
  PlainVerdict take() { return std::move(out_); }

  bool null() override {
    if (building()) return forward([&](auto& dom) { return dom.null(); });
    if (!expecting()) return odd();
    switch (member_->kind) {
      case Kind::kVerdict:
        out_.record.verdict.reset();
        return key_value(json(nullptr));
      case Kind::kOptionalBool:
        out_.record.refutes_if.reset();
        return done();
      case Kind::kOptionalUnsigned:
        out_.record.rerun_of.reset();
        return key_value(json(nullptr));
      case Kind::kJson:
        return json_scalar(json(nullptr));
      default:
        return odd();
    }
  }
  bool boolean(bool value) override {
    if (building()) return forward([&](auto& dom) { return dom.boolean(value); });
    if (!expecting()) return odd();
    if (member_->kind == Kind::kOptionalBool) {
      out_.record.refutes_if = value;
      return done();
    }
    return member_->kind == Kind::kJson ? json_scalar(json(value)) : odd();
  }
  bool number_integer(number_integer_t value) override {
    if (building()) return forward([&](auto& dom) { return dom.number_integer(value); });
    if (!expecting()) return odd();
    if (member_->kind == Kind::kInt) return integer(value);
    return member_->kind == Kind::kJson ? json_scalar(json(value)) : odd();
  }
  bool number_unsigned(number_unsigned_t value) override {
    if (building()) return forward([&](auto& dom) { return dom.number_unsigned(value); });
    if (!expecting()) return odd();
    if (member_->kind == Kind::kInt) {
      if (value > static_cast<number_unsigned_t>(std::numeric_limits<int>::max())) return odd();
      return integer(static_cast<number_integer_t>(value));
    }
    if (member_->kind == Kind::kOptionalUnsigned) {
      out_.record.rerun_of = static_cast<std::uint64_t>(value);
      return key_value(json(value));
    }
    return member_->kind == Kind::kJson ? json_scalar(json(value)) : odd();
  }
  bool number_float(number_float_t value, const string_t& text) override {
    if (building()) return forward([&](auto& dom) { return dom.number_float(value, text); });
    if (!expecting()) return odd();
    return member_->kind == Kind::kJson ? json_scalar(json(value)) : odd();
  }
  bool string(string_t& value) override {
    if (building()) return forward([&](auto& dom) { return dom.string(value); });
    if (!expecting()) return odd();
    switch (member_->kind) {
      case Kind::kString:
        if (member_->field == Field::kInputsKey) {
          out_.key_fields["inputs_key"] = value;
          *string_field() = std::move(value);
          return done();
        }
        *string_field() = std::move(value);
        return done();
      case Kind::kRole: {
        const std::optional<Role> role = parse_role(value);
        if (!role) return odd();
        out_.record.role = *role;
        return done();
      }
      case Kind::kVerdict: {
        const std::optional<Verdict> verdict = parse_verdict(value);
        if (!verdict) return odd();
        out_.record.verdict = *verdict;
        return key_value(json(std::move(value)));
      }
      case Kind::kJson:
        return json_scalar(json(std::move(value)));
      default:
        return odd();
    }
  }
  bool binary(binary_t&) override { return odd(); }
  bool start_object(std::size_t size) override {
    if (building()) {
      ++sub_depth_;
      return forward([&](auto& dom) { return dom.start_object(size); });
    }
    if (depth_ == 0) {  // the payload itself
      if (finished_) return odd();
      depth_ = 1;
      return true;
    }
    if (!expecting()) return odd();
    if (member_->field == Field::kProvenance) {
      depth_ = 2;
      member_ = nullptr;
      return true;
    }
    if (member_->kind != Kind::kJson) return odd();
    begin_json();
    ++sub_depth_;
    return forward([&](auto& dom) { return dom.start_object(size); });
  }
  bool key(string_t& name) override {
    if (building()) return forward([&](auto& dom) { return dom.key(name); });
    member_ = depth_ == 1   ? member_named(kRecordMembers, name)
              : depth_ == 2 ? member_named(kProvenanceMembers, name)
                            : nullptr;
    if (member_ == nullptr) return odd();  // a member the record does not hold
    bool& seen = seen_[static_cast<std::size_t>(member_->field)];
    if (seen) return odd();  // twice: the full parse decides which one counts
    seen = true;
    return true;
  }
  bool end_object() override {
    if (building()) {
      const bool ok = forward([&](auto& dom) { return dom.end_object(); });
      return ok && end_container();
    }
    if (depth_ == 2) {
      depth_ = 1;
      return true;
    }
    depth_ = 0;
    finished_ = true;
    return true;
  }
  bool start_array(std::size_t size) override {
    if (building()) {
      ++sub_depth_;
      return forward([&](auto& dom) { return dom.start_array(size); });
    }
    if (!expecting() || member_->kind != Kind::kJson || member_->field == Field::kProvenance) {
      return odd();
    }
    begin_json();
    ++sub_depth_;
    return forward([&](auto& dom) { return dom.start_array(size); });
  }
  bool end_array() override {
    if (!building()) return odd();
    const bool ok = forward([&](auto& dom) { return dom.end_array(); });
    return ok && end_container();
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return odd();
  }

 private:
  using DomBuilder = nlohmann::detail::json_sax_dom_parser<json>;

  bool odd() {
    odd_ = true;
    return false;  // stops the parse: the full parse decides
  }
  // A member's value is due (its key was read, in the payload or its provenance).
  bool expecting() const { return depth_ > 0 && member_ != nullptr; }
  bool building() const { return builder_.has_value(); }
  bool done() {
    member_ = nullptr;
    return true;
  }
  bool integer(number_integer_t value) {
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
      return odd();
    }
    const int number = static_cast<int>(value);
    switch (member_->field) {
      case Field::kClaimVersion:
        out_.record.claim_version = number;
        return key_value(json(value));
      case Field::kRosterIndex:
        out_.record.roster_index = number;
        return done();
      case Field::kExitStatus:
        out_.record.provenance.exit_status = number;
        return done();
      default:
        return odd();
    }
  }
  // The member's value, kept for verdict_unique_key.
  bool key_value(json value) {
    out_.key_fields[std::string(member_->name)] = std::move(value);
    return done();
  }
  std::string* string_field() {
    VerdictRecord& r = out_.record;
    Provenance& p = r.provenance;
    switch (member_->field) {
      case Field::kClaimHash:
        return &r.claim_hash;
      case Field::kAgent:
        return &r.agent;
      case Field::kInputsKey:
        return &r.inputs_key;
      case Field::kReason:
        return &r.reason;
      case Field::kAgentPath:
        return &p.agent_path;
      case Field::kAgentSha256:
        return &p.agent_sha256;
      case Field::kAgentName:
        return &p.agent_name;
      case Field::kAgentVersion:
        return &p.agent_version;
      case Field::kModelPath:
        return &p.model_path;
      case Field::kModelSha256:
        return &p.model_sha256;
      case Field::kProjectCommit:
        return &p.project_commit;
      case Field::kClaimCommit:
        return &p.claim_commit;
      case Field::kHost:
        return &p.host;
      case Field::kStartTime:
        return &p.start_time;
      case Field::kEndTime:
        return &p.end_time;
      case Field::kStderrTail:
        return &p.stderr_tail;
      case Field::kJobSha256:
        return &p.job_sha256;
      default:
        return nullptr;  // not reached: every kString member is listed
    }
  }
  void begin_json() {
    value_ = json();
    builder_.emplace(value_, /*allow_exceptions=*/false);
    sub_depth_ = 0;
  }
  template <typename Event>
  bool forward(Event&& event) {
    const bool ok = event(*builder_);
    if (!ok || builder_->is_errored()) return odd();
    return sub_depth_ == 0 ? finish_json() : true;  // a scalar member is done at once
  }
  bool end_container() {
    --sub_depth_;
    return sub_depth_ == 0 ? finish_json() : true;
  }
  bool json_scalar(json value) {
    value_ = std::move(value);
    return finish_json();
  }
  // The member's value complete: converted as verdict_record_from converts it.
  bool finish_json() {
    builder_.reset();
    VerdictRecord& r = out_.record;
    try {
      switch (member_->field) {
        case Field::kParams:
          r.params = std::move(value_);
          break;
        case Field::kLets:
          r.lets = std::move(value_);
          break;
        case Field::kMetrics:
          r.metrics = std::move(value_);
          break;
        case Field::kVariants:
          r.variants = value_.get<std::vector<VariantRecord>>();
          break;
        case Field::kChecks:
          r.checks = value_.get<std::vector<CheckRecord>>();
          break;
        case Field::kWithinResolution:
          r.within_resolution = std::move(value_);
          break;
        case Field::kRefutesIfWithinResolution:
          r.refutes_if_within_resolution = std::move(value_);
          break;
        case Field::kNotes:
          r.notes = std::move(value_);
          break;
        case Field::kConfinement:
          r.provenance.confinement = value_.get<Confinement>();
          break;
        case Field::kComputingPath:
          r.provenance.computing_path = std::move(value_);
          break;
        default:
          return odd();  // the provenance as anything but an object
      }
    } catch (const json::exception&) {
      return odd();  // the full parse says what is wrong
    }
    return done();
  }

  PlainVerdict out_;
  int depth_ = 0;          // 0 outside the payload, 1 in it, 2 in its provenance
  bool finished_ = false;  // the payload's object was closed
  bool odd_ = false;
  const Member* member_ = nullptr;  // whose value is due
  bool seen_[static_cast<std::size_t>(Field::kCount)] = {};
  json value_;                         // a JSON member being built
  std::optional<DomBuilder> builder_;  // while one is
  int sub_depth_ = 0;                  // containers open in it
};

}  // namespace

std::optional<PlainVerdict> read_plain_verdict(std::string_view payload) {
  PlainVerdictReader reader;
  const bool parsed = json::sax_parse(payload.begin(), payload.end(), &reader);
  if (!reader.plain(parsed)) return std::nullopt;
  return reader.take();
}

}  // namespace proofline::claims
