#include "src/ledger/checkpoint.h"

#include "src/ledger/small_file.h"

namespace proofline::ledger {

std::string checkpoint_text(const CheckpointBody& body) {
  std::string text = body.origin + "\n" + std::to_string(body.size) + "\n" +
                     note::base64_encode(std::string_view(
                         reinterpret_cast<const char*>(body.root.data()), body.root.size())) +
                     "\n";
  for (const std::string& line : body.extensions) text += line + "\n";
  return text;
}

Status parse_checkpoint_text(std::string_view text, const std::string& where,
                             CheckpointBody* body) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) {
      return Status::invalid_argument(where + ": checkpoint text does not end in a newline");
    }
    lines.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  auto bad = [&](std::size_t line, const std::string& what) {
    return Status::invalid_argument(where + ":" + std::to_string(line) + ": " + what);
  };
  if (lines.size() < 3) {
    return Status::invalid_argument(where +
                                    ": expected a checkpoint: origin, tree size and root lines");
  }
  CheckpointBody parsed;
  parsed.origin = lines[0];
  if (parsed.origin.empty()) return bad(1, "expected the origin, found an empty line");
  const std::string& size = lines[1];
  const bool digits = !size.empty() && size.size() <= 19 &&
                      size.find_first_not_of("0123456789") == std::string::npos &&
                      (size == "0" || size[0] != '0');
  if (!digits) {
    return bad(2, "expected the tree size in decimal without leading zeroes, found '" + size + "'");
  }
  parsed.size = std::stoull(size);
  std::string root;
  if (!note::base64_decode(lines[2], &root) || root.size() != 32) {
    return bad(3, "expected the base64 of a 32-byte root hash, found '" + lines[2] + "'");
  }
  std::copy(root.begin(), root.end(), parsed.root.begin());
  for (std::size_t i = 3; i < lines.size(); ++i) {
    if (lines[i].empty()) return bad(i + 1, "empty extension line");
    parsed.extensions.push_back(lines[i]);
  }
  *body = std::move(parsed);
  return Status::success();
}

Status parse_signed_checkpoint(std::string_view note_text, const std::string& where,
                               SignedCheckpoint* checkpoint) {
  SignedCheckpoint parsed;
  parsed.note_text = std::string(note_text);
  Status status = note::parse_note(note_text, where, &parsed.note);
  if (status.ok()) status = parse_checkpoint_text(parsed.note.text, where, &parsed.body);
  if (status.ok()) *checkpoint = std::move(parsed);
  return status;
}

Status read_checkpoint_file(const std::string& path, SignedCheckpoint* checkpoint) {
  std::string text;
  Status status = read_small_file(path, kMaxCheckpointFileBytes, "a checkpoint file", &text);
  return status.ok() ? parse_signed_checkpoint(text, path, checkpoint) : status;
}

Status check_log_signature(const SignedCheckpoint& checkpoint, const note::Verifier& key,
                           const std::string& where) {
  switch (note::check(checkpoint.note, key)) {
    case note::Check::kNoSignature:
      return Status::invalid_argument(where + ": not signed by the key " + key.name + "+" +
                                      key.text().substr(key.name.size() + 1, 8));
    case note::Check::kBadSignature:
      return Status::corruption(where + ": the signature by " + key.name +
                                " does not verify: the checkpoint was altered or forged");
    case note::Check::kVerified:
      break;
  }
  if (checkpoint.body.origin != key.name) {
    return Status::corruption(where + ": origin '" + checkpoint.body.origin +
                              "' is not the log key's name '" + key.name + "'");
  }
  return Status::success();
}

std::string sign_checkpoint(const note::Signer& signer, std::uint64_t size, const Hash& root) {
  CheckpointBody body;
  body.origin = signer.name;
  body.size = size;
  body.root = root;
  return note::sign(checkpoint_text(body), signer);
}

std::string format_proof(const std::vector<Hash>& proof) {
  std::string text;
  for (const Hash& hash : proof) {
    text += note::base64_encode(
                std::string_view(reinterpret_cast<const char*>(hash.data()), hash.size())) +
            "\n";
  }
  return text;
}

Status parse_proof(std::string_view text, const std::string& where, std::vector<Hash>* proof) {
  proof->clear();
  std::size_t line_number = 0;
  while (!text.empty()) {
    ++line_number;
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    if (line.empty()) continue;
    std::string bytes;
    if (!note::base64_decode(line, &bytes) || bytes.size() != 32) {
      return Status::invalid_argument(where + ":" + std::to_string(line_number) +
                                      ": expected the base64 of a 32-byte hash");
    }
    Hash hash{};
    std::copy(bytes.begin(), bytes.end(), hash.begin());
    proof->push_back(hash);
  }
  return Status::success();
}

}  // namespace proofline::ledger
