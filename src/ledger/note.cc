#include "src/ledger/note.h"

#include <openssl/evp.h>
#include <openssl/rand.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/common/sha256.h"
#include "src/ledger/small_file.h"

namespace proofline::ledger::note {
namespace {

constexpr char kPrivatePrefix[] = "PRIVATE+KEY+";
constexpr char kDash[] = "\xE2\x80\x94 ";  // U+2014 EM DASH, space
constexpr std::size_t kMaxSignatures = 100;

struct PkeyDeleter {
  void operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
};
struct MdContextDeleter {
  void operator()(EVP_MD_CTX* context) const { EVP_MD_CTX_free(context); }
};
using Pkey = std::unique_ptr<EVP_PKEY, PkeyDeleter>;
using MdContext = std::unique_ptr<EVP_MD_CTX, MdContextDeleter>;

const unsigned char* bytes_of(std::string_view text) {
  return reinterpret_cast<const unsigned char*>(text.data());
}

std::string hex8(std::uint32_t id) {
  char buffer[9];
  std::snprintf(buffer, sizeof buffer, "%08x", id);
  return buffer;
}

bool parse_hex8(std::string_view text, std::uint32_t* id) {
  if (text.size() != 8) return false;
  std::uint32_t value = 0;
  for (char c : text) {
    int digit;
    if (c >= '0' && c <= '9') {
      digit = c - '0';
    } else if (c >= 'a' && c <= 'f') {
      digit = c - 'a' + 10;
    } else {
      return false;
    }
    value = value << 4 | static_cast<std::uint32_t>(digit);
  }
  *id = value;
  return true;
}

std::string big_endian(std::uint64_t value, int bytes) {
  std::string out(static_cast<std::size_t>(bytes), '\0');
  for (int i = bytes - 1; i >= 0; --i) {
    out[static_cast<std::size_t>(i)] = static_cast<char>(value & 0xff);
    value >>= 8;
  }
  return out;
}

std::uint64_t read_big_endian(std::string_view bytes) {
  std::uint64_t value = 0;
  for (char c : bytes) value = value << 8 | static_cast<unsigned char>(c);
  return value;
}

bool valid_utf8(std::string_view text) {
  try {
    (void)nlohmann::json(std::string(text))
        .dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);
    return true;
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}

Status bad(const std::string& where, const std::string& what) {
  return Status::invalid_argument(where + ": " + what);
}

std::string trimmed(std::string_view text) {
  std::size_t begin = 0;
  std::size_t end = text.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(text[begin]))) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(text[end - 1]))) --end;
  return std::string(text.substr(begin, end - begin));
}

std::string public_key_of_seed(std::string_view seed) {
  Pkey key(EVP_PKEY_new_raw_private_key(EVP_PKEY_ED25519, nullptr, bytes_of(seed), seed.size()));
  std::string public_key(32, '\0');
  std::size_t length = public_key.size();
  if (!key ||
      EVP_PKEY_get_raw_public_key(key.get(), reinterpret_cast<unsigned char*>(public_key.data()),
                                  &length) != 1 ||
      length != 32) {
    return "";
  }
  return public_key;
}

Status read_whole(const std::string& path, std::string* text) {
  return read_small_file(path, kMaxSmallFileBytes, "a key file", text);
}

// Splits "NAME+HASH+BASE64" (the name holds no '+', the base64 may) and decodes
// the 33-byte type-and-key material.
bool split_key_text(const std::string& text, std::string* name, std::uint32_t* id,
                    std::string* material) {
  const std::size_t middle = text.find('+');
  if (middle == std::string::npos || text.size() < middle + 10 || text[middle + 9] != '+') {
    return false;
  }
  *name = text.substr(0, middle);
  return valid_key_name(*name) && parse_hex8(text.substr(middle + 1, 8), id) &&
         base64_decode(text.substr(middle + 10), material) && material->size() == 33;
}

std::string cosigned_message(const std::string& text, std::uint64_t timestamp) {
  return "cosignature/v1\ntime " + std::to_string(timestamp) + "\n" + text;
}

}  // namespace

std::string base64_encode(std::string_view bytes) {
  std::string out(4 * ((bytes.size() + 2) / 3) + 1, '\0');
  const int written = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()), bytes_of(bytes),
                                      static_cast<int>(bytes.size()));
  out.resize(static_cast<std::size_t>(written));
  return out;
}

bool base64_decode(std::string_view text, std::string* bytes) {
  if (text.size() % 4 != 0) return false;
  std::size_t padding = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool alphabet = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                          (c >= '0' && c <= '9') || c == '+' || c == '/';
    if (c == '=') {
      if (i + 2 < text.size()) return false;
      ++padding;
    } else if (!alphabet || padding > 0) {
      return false;
    }
  }
  std::string out(text.size() / 4 * 3, '\0');
  const int written = EVP_DecodeBlock(reinterpret_cast<unsigned char*>(out.data()), bytes_of(text),
                                      static_cast<int>(text.size()));
  if (written < 0 || static_cast<std::size_t>(written) < padding) return false;
  out.resize(static_cast<std::size_t>(written) - padding);
  // Non-canonical encodings (stray bits in the last character) are refused.
  if (base64_encode(out) != text) return false;
  *bytes = std::move(out);
  return true;
}

bool valid_key_name(std::string_view name) {
  if (name.empty() || !valid_utf8(name)) return false;
  for (char c : name) {
    if (static_cast<unsigned char>(c) <= 0x20 || c == '+' || c == 0x7f) return false;
  }
  // The Unicode spaces (White_Space) beyond ASCII, in UTF-8.
  static const char* const kSpaces[] = {
      "\xC2\x85",     "\xC2\xA0",     "\xE1\x9A\x80", "\xE2\x80\x80", "\xE2\x80\x81",
      "\xE2\x80\x82", "\xE2\x80\x83", "\xE2\x80\x84", "\xE2\x80\x85", "\xE2\x80\x86",
      "\xE2\x80\x87", "\xE2\x80\x88", "\xE2\x80\x89", "\xE2\x80\x8A", "\xE2\x80\xA8",
      "\xE2\x80\xA9", "\xE2\x80\xAF", "\xE2\x81\x9F", "\xE3\x80\x80"};
  for (const char* space : kSpaces) {
    if (name.find(space) != std::string_view::npos) return false;
  }
  return true;
}

std::uint32_t key_id(std::string_view name, std::uint8_t type, std::string_view public_key) {
  std::string material(name);
  material += '\n';
  material += static_cast<char>(type);
  material += public_key;
  const Sha256Digest digest = sha256(material);
  return static_cast<std::uint32_t>(digest[0]) << 24 | static_cast<std::uint32_t>(digest[1]) << 16 |
         static_cast<std::uint32_t>(digest[2]) << 8 | digest[3];
}

std::string Verifier::text() const {
  return name + "+" + hex8(id) + "+" +
         base64_encode(std::string(1, static_cast<char>(type)) + public_key);
}

bool Verifier::verify_raw(std::string_view message, std::string_view signature) const {
  if (signature.size() != 64 || public_key.size() != 32) return false;
  Pkey key(EVP_PKEY_new_raw_public_key(EVP_PKEY_ED25519, nullptr, bytes_of(public_key), 32));
  MdContext context(EVP_MD_CTX_new());
  if (!key || !context ||
      EVP_DigestVerifyInit(context.get(), nullptr, nullptr, nullptr, key.get()) != 1) {
    return false;
  }
  return EVP_DigestVerify(context.get(), bytes_of(signature), signature.size(), bytes_of(message),
                          message.size()) == 1;
}

std::string Signer::text() const {
  return std::string(kPrivatePrefix) + name + "+" + hex8(id) + "+" +
         base64_encode(std::string(1, static_cast<char>(kEd25519)) + seed);
}

Verifier Signer::verifier() const { return Verifier{name, id, kEd25519, public_key}; }

Verifier Signer::cosignature_verifier() const {
  return Verifier{name, key_id(name, kCosignatureV1, public_key), kCosignatureV1, public_key};
}

std::string Signer::sign_raw(std::string_view message) const {
  // Loading a raw Ed25519 private key derives its public key, a scalar
  // multiplication as dear as the signature: the ledger signs at every append, so
  // each thread keeps the key it loaded last.
  thread_local std::string loaded_seed;
  thread_local Pkey loaded;
  if (!loaded || loaded_seed != seed) {
    loaded.reset(
        EVP_PKEY_new_raw_private_key(EVP_PKEY_ED25519, nullptr, bytes_of(seed), seed.size()));
    loaded_seed = loaded ? seed : std::string();
  }
  EVP_PKEY* key = loaded.get();
  MdContext context(EVP_MD_CTX_new());
  std::string signature(64, '\0');
  std::size_t length = signature.size();
  if (!key || !context || EVP_DigestSignInit(context.get(), nullptr, nullptr, nullptr, key) != 1 ||
      EVP_DigestSign(context.get(), reinterpret_cast<unsigned char*>(signature.data()), &length,
                     bytes_of(message), message.size()) != 1 ||
      length != 64) {
    throw std::runtime_error("OpenSSL: Ed25519 signing failed");
  }
  return signature;
}

Status generate_signer(const std::string& name, Signer* signer) {
  if (!valid_key_name(name)) {
    return Status::invalid_argument("key name '" + name +
                                    "': expected a non-empty name without spaces or '+'");
  }
  std::string seed(32, '\0');
  if (RAND_bytes(reinterpret_cast<unsigned char*>(seed.data()), 32) != 1) {
    return Status::io_error("OpenSSL: cannot draw a random Ed25519 key");
  }
  signer->name = name;
  signer->seed = seed;
  signer->public_key = public_key_of_seed(seed);
  if (signer->public_key.empty()) return Status::io_error("OpenSSL: cannot derive an Ed25519 key");
  signer->id = key_id(name, kEd25519, signer->public_key);
  return Status::success();
}

Status parse_signer(std::string_view raw, const std::string& where, Signer* signer) {
  const std::string text = trimmed(raw);
  const std::string expected = "expected PRIVATE+KEY+NAME+HASH+BASE64 (a signed-note signer key)";
  if (text.rfind(kPrivatePrefix, 0) != 0) return bad(where, expected);
  Signer parsed;
  std::string key;
  if (!split_key_text(text.substr(sizeof kPrivatePrefix - 1), &parsed.name, &parsed.id, &key)) {
    return bad(where, expected);
  }
  if (static_cast<std::uint8_t>(key[0]) != kEd25519) {
    return bad(where, "expected an Ed25519 key (type 0x01)");
  }
  parsed.seed = key.substr(1);
  parsed.public_key = public_key_of_seed(parsed.seed);
  if (parsed.public_key.empty()) return bad(where, "not an Ed25519 private key");
  if (key_id(parsed.name, kEd25519, parsed.public_key) != parsed.id) {
    return bad(where, "key hash " + hex8(parsed.id) + " does not match the key (expected " +
                          hex8(key_id(parsed.name, kEd25519, parsed.public_key)) + ")");
  }
  *signer = std::move(parsed);
  return Status::success();
}

Status parse_verifier(std::string_view raw, const std::string& where, Verifier* verifier) {
  const std::string text = trimmed(raw);
  const std::string expected = "expected NAME+HASH+BASE64 (a signed-note verifier key)";
  if (text.rfind(kPrivatePrefix, 0) == 0) {
    return bad(where, "this is a private signer key; expected the verifier key (.vkey)");
  }
  Verifier parsed;
  std::string key;
  if (!split_key_text(text, &parsed.name, &parsed.id, &key)) return bad(where, expected);
  parsed.type = static_cast<std::uint8_t>(key[0]);
  if (parsed.type != kEd25519 && parsed.type != kCosignatureV1) {
    return bad(where, "expected an Ed25519 (0x01) or cosignature/v1 (0x04) key");
  }
  parsed.public_key = key.substr(1);
  if (key_id(parsed.name, parsed.type, parsed.public_key) != parsed.id) {
    return bad(where, "key hash " + hex8(parsed.id) + " does not match the key");
  }
  *verifier = std::move(parsed);
  return Status::success();
}

Status read_signer_file(const std::string& path, Signer* signer) {
  std::string text;
  Status status = read_whole(path, &text);
  struct stat info {};
  // As ssh does: a private key others may read is no longer only its owner's.
  if (status.ok() && ::stat(path.c_str(), &info) == 0 && (info.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(info.st_mode & 07777));
    return Status::invalid_argument(
        path + ": the private key is readable by group or others (mode " + mode +
        "); run chmod 600 " + path + " (and consider it compromised if others could read it)");
  }
  return status.ok() ? parse_signer(text, path, signer) : status;
}

Status read_verifier_file(const std::string& path, Verifier* verifier) {
  std::string text;
  Status status = read_whole(path, &text);
  return status.ok() ? parse_verifier(text, path, verifier) : status;
}

Status parse_note(std::string_view note, const std::string& where, Note* parsed) {
  if (!valid_utf8(note)) return bad(where, "expected a signed note in UTF-8");
  for (std::size_t i = 0; i < note.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(note[i]);
    if ((c < 0x20 && c != '\n') || c == 0x7f) {
      return bad(where, "byte " + std::to_string(i) +
                            ": control character in a signed note (only newlines are allowed)");
    }
  }
  if (note.empty() || note.back() != '\n') return bad(where, "expected a note ending in a newline");
  const std::size_t split = note.rfind("\n\n");
  if (split == std::string_view::npos) {
    return bad(where, "expected the note text, a blank line, then signature lines");
  }
  Note out;
  out.text = std::string(note.substr(0, split + 1));
  std::string_view lines = note.substr(split + 2);
  std::size_t line_number = 0;
  for (const char* c = out.text.c_str(); *c; ++c) line_number += *c == '\n';
  line_number += 1;
  while (!lines.empty()) {
    ++line_number;
    const std::size_t end = lines.find('\n');
    const std::string_view line = lines.substr(0, end);
    lines.remove_prefix(end + 1);
    const std::string at = where + ":" + std::to_string(line_number);
    const std::string expected = "expected a signature line '— NAME BASE64'";
    if (line.rfind(kDash, 0) != 0) return bad(at, expected);
    const std::string_view rest = line.substr(sizeof kDash - 1);
    const std::size_t space = rest.find(' ');
    if (space == std::string_view::npos) return bad(at, expected);
    Signature signature;
    signature.name = std::string(rest.substr(0, space));
    std::string decoded;
    if (!valid_key_name(signature.name) || !base64_decode(rest.substr(space + 1), &decoded) ||
        decoded.size() < 5) {
      return bad(at, expected);
    }
    signature.id = static_cast<std::uint32_t>(read_big_endian(decoded.substr(0, 4)));
    signature.bytes = decoded.substr(4);
    out.signatures.push_back(std::move(signature));
    if (out.signatures.size() > kMaxSignatures) {
      return bad(where, "more than " + std::to_string(kMaxSignatures) + " signatures");
    }
  }
  if (out.signatures.empty()) return bad(where, "expected at least one signature line");
  *parsed = std::move(out);
  return Status::success();
}

std::string signature_line(const std::string& name, std::uint32_t id, std::string_view bytes) {
  return std::string(kDash) + name + " " + base64_encode(big_endian(id, 4) + std::string(bytes)) +
         "\n";
}

std::string sign(const std::string& text, const Signer& signer) {
  return text + "\n" + signature_line(signer.name, signer.id, signer.sign_raw(text));
}

std::string cosignature_line(const std::string& text, const Signer& signer,
                             std::uint64_t timestamp) {
  const Verifier cosigner = signer.cosignature_verifier();
  const std::string signature = signer.sign_raw(cosigned_message(text, timestamp));
  return signature_line(cosigner.name, cosigner.id, big_endian(timestamp, 8) + signature);
}

Check check(const Note& note, const Verifier& verifier) {
  Check result = Check::kNoSignature;
  for (const Signature& signature : note.signatures) {
    if (signature.name != verifier.name || signature.id != verifier.id) continue;
    bool good = false;
    if (verifier.type == kCosignatureV1) {
      good = signature.bytes.size() == 72 &&
             verifier.verify_raw(
                 cosigned_message(note.text, read_big_endian(signature.bytes.substr(0, 8))),
                 std::string_view(signature.bytes).substr(8));
    } else {
      good = verifier.verify_raw(note.text, signature.bytes);
    }
    if (!good) return Check::kBadSignature;
    result = Check::kVerified;
  }
  return result;
}

}  // namespace proofline::ledger::note
