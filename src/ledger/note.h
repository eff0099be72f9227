#pragma once
// C2SP signed notes (c2sp.org/signed-note) with Ed25519 keys through OpenSSL's
// libcrypto: the key texts, the signature lines, and parsing a note.
//
//   signer key    PRIVATE+KEY+<name>+<hex key ID>+base64(0x01 || 32-byte seed)
//   verifier key  <name>+<hex key ID>+base64(0x01 || 32-byte public key)
//   key ID        SHA-256(name || 0x0A || type || public key)[:4], big-endian
//   note          text (ending in a newline) ‖ "\n" ‖ one line per signature:
//                 "— <name> base64(key ID || signature)\n"
//
// Two signature types are produced: 0x01, Ed25519 over the note text (the log's
// signature, and the witness's plain line), and 0x04, the timestamped Ed25519
// cosignature of c2sp.org/tlog-cosignature (over "cosignature/v1\ntime T\n" ‖ text).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/ledger/ledger.h"

namespace proofline::ledger::note {

inline constexpr std::uint8_t kEd25519 = 0x01;
inline constexpr std::uint8_t kCosignatureV1 = 0x04;

/// RFC 4648 §4 base64 with padding.
std::string base64_encode(std::string_view bytes);
/// Strict RFC 4648 §4 decoding (padding required, no whitespace); false on anything else.
bool base64_decode(std::string_view text, std::string* bytes);

/// Non-empty, no Unicode space (checked: ASCII space and controls, U+00A0, U+2000-U+200A,
/// U+3000...), no '+'.
bool valid_key_name(std::string_view name);

/// SHA-256(name || 0x0A || type || public_key)[:4] as a big-endian uint32.
std::uint32_t key_id(std::string_view name, std::uint8_t type, std::string_view public_key);

/// A public key that checks signatures of one name, ID and type.
struct Verifier {
  std::string name;
  std::uint32_t id = 0;
  std::uint8_t type = kEd25519;  // kEd25519 or kCosignatureV1
  std::string public_key;        // 32 bytes

  /// The vkey text "<name>+<hex id>+base64(type || key)".
  std::string text() const;
  /// Whether `signature` (64 bytes) is an Ed25519 signature of `message` by this key.
  bool verify_raw(std::string_view message, std::string_view signature) const;
};

/// A private key. Signs with type 0x01; `cosigner()` gives the 0x04 identity of the
/// same key (a different key ID, as the spec requires when a key is reused).
struct Signer {
  std::string name;
  std::uint32_t id = 0;
  std::string seed;        // 32 bytes, RFC 8032 private key
  std::string public_key;  // 32 bytes

  /// "PRIVATE+KEY+<name>+<hex id>+base64(0x01 || seed)".
  std::string text() const;
  Verifier verifier() const;
  /// The verifier of this key's tlog-cosignature/v1 signatures (type 0x04).
  Verifier cosignature_verifier() const;
  /// Raw 64-byte Ed25519 signature of `message`.
  std::string sign_raw(std::string_view message) const;
};

/// A new Ed25519 key named `name` (OpenSSL's random generator).
Status generate_signer(const std::string& name, Signer* signer);
/// Parses a signer key text (surrounding whitespace ignored); `where` names it in errors.
Status parse_signer(std::string_view text, const std::string& where, Signer* signer);
/// Parses a verifier key text of type 0x01 or 0x04.
Status parse_verifier(std::string_view text, const std::string& where, Verifier* verifier);

/// Reads a key file (signer or verifier) whole.
Status read_signer_file(const std::string& path, Signer* signer);
Status read_verifier_file(const std::string& path, Verifier* verifier);

struct Signature {
  std::string name;
  std::uint32_t id = 0;
  std::string bytes;  // what follows the key ID: the signature (and a timestamp for 0x04)
};

struct Note {
  std::string text;  // up to and including its final newline
  std::vector<Signature> signatures;
};

/// Parses a signed note. Expects valid UTF-8, no control characters but newline,
/// a text ending in newline, a blank line, and at least one well-formed
/// signature line (at most 100).
Status parse_note(std::string_view note, const std::string& where, Note* parsed);

/// "— <name> base64(id || bytes)\n".
std::string signature_line(const std::string& name, std::uint32_t id, std::string_view bytes);
/// The note text followed by the blank line and the signer's Ed25519 line.
std::string sign(const std::string& text, const Signer& signer);
/// The tlog-cosignature/v1 line by `signer` over checkpoint `text` at POSIX time `timestamp`.
std::string cosignature_line(const std::string& text, const Signer& signer,
                             std::uint64_t timestamp);

enum class Check { kVerified, kNoSignature, kBadSignature };
/// Looks for the signature of `verifier` (same name and ID) in `note` and checks it
/// (a 0x04 verifier checks the cosignature/v1 message).
Check check(const Note& note, const Verifier& verifier);

}  // namespace proofline::ledger::note
