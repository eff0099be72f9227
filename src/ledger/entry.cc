// The parts of the ledger contract that do not touch the file: entry kinds, the
// leaf bytes, status text and where the ledger lives.
#include <cstdlib>
#include <stdexcept>

#include "src/common/sha256.h"
#include "src/ledger/ledger.h"

namespace proofline::ledger {
namespace {

// Printable ASCII without quote or backslash is written as is by every JSON
// serializer; anything else goes through nlohmann's.
bool is_plain(const std::string& text) {
  for (char c : text) {
    if (c < 0x20 || c > 0x7e || c == '"' || c == '\\') return false;
  }
  return true;
}

std::string json_string(const std::string& text) {
  try {
    return nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);
  } catch (const nlohmann::json::type_error& error) {
    throw std::invalid_argument(std::string("expected valid UTF-8: ") + error.what());
  }
}

// Appends `text` as a JSON string literal exactly as canonical_json writes it.
void append_json_string(const std::string& text, std::string* out) {
  if (is_plain(text)) {
    *out += '"';
    *out += text;
    *out += '"';
    return;
  }
  *out += json_string(text);
}

}  // namespace

const char* to_string(EntryKind kind) {
  switch (kind) {
    case EntryKind::kClaimRegistered:
      return "claim_registered";
    case EntryKind::kClaimAmended:
      return "claim_amended";
    case EntryKind::kVerdict:
      return "verdict";
    case EntryKind::kTreeHead:
      return "tree_head";
  }
  return "unknown";
}

std::optional<EntryKind> parse_entry_kind(const std::string& text) {
  for (EntryKind kind : {EntryKind::kClaimRegistered, EntryKind::kClaimAmended, EntryKind::kVerdict,
                         EntryKind::kTreeHead}) {
    if (text == to_string(kind)) return kind;
  }
  return std::nullopt;
}

// canonical_json of {claim_id, [claims_map,] kind, payload_sha256, seq, time}: the keys are
// written in their sorted byte order, so this is the same string canonical_json
// would give, without building a JSON document (verify recomputes a million).
std::string entry_bytes(std::uint64_t seq, EntryKind kind, const std::string& claim_id,
                        const std::string& time, const std::string& canonical_payload,
                        const Hash* claims_map) {
  return entry_bytes_of_digest(seq, kind, claim_id, time, sha256_hex(canonical_payload),
                               claims_map);
}

std::string entry_bytes(const Entry& entry) {
  return entry_bytes(entry.seq, entry.kind, entry.claim_id, entry.time, entry.payload,
                     entry.claims_map ? &*entry.claims_map : nullptr);
}

std::string entry_bytes_of_digest(std::uint64_t seq, EntryKind kind, const std::string& claim_id,
                                  const std::string& time, const std::string& payload_sha256,
                                  const Hash* claims_map) {
  std::string bytes;
  bytes.reserve(240 + claim_id.size() + time.size());
  bytes += "{\"claim_id\":";
  append_json_string(claim_id, &bytes);
  if (claims_map != nullptr) {
    bytes += ",\"claims_map\":\"";
    bytes += to_hex(*claims_map);
    bytes += '"';
  }
  bytes += ",\"kind\":\"";
  bytes += to_string(kind);
  bytes += "\",\"payload_sha256\":\"";
  bytes += payload_sha256;
  bytes += "\",\"seq\":";
  bytes += std::to_string(seq);
  bytes += ",\"time\":";
  append_json_string(time, &bytes);
  bytes += '}';
  return bytes;
}

void check_leaf_text(const std::string& text) {
  if (!is_plain(text)) json_string(text);
}

std::string Status::to_string() const {
  const char* prefix = "OK";
  switch (code_) {
    case Code::kOk:
      return "OK";
    case Code::kNotFound:
      prefix = "Not found: ";
      break;
    case Code::kCorruption:
      prefix = "Corruption: ";
      break;
    case Code::kIoError:
      prefix = "IO error: ";
      break;
    case Code::kInvalidArgument:
      prefix = "Invalid argument: ";
      break;
    case Code::kNotSupported:
      prefix = "Not supported: ";
      break;
    case Code::kConflict:
      prefix = "Conflict: ";
      break;
  }
  return prefix + message_;
}

}  // namespace proofline::ledger
