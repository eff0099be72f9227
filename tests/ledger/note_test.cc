// Signed notes and checkpoints against the C2SP texts (signed-note, tlog-checkpoint,
// tlog-cosignature), RFC 4648 base64 and RFC 8032 Ed25519 vectors.
#include "src/ledger/note.h"

#include <gtest/gtest.h>

#include "src/common/sha256.h"
#include "src/ledger/checkpoint.h"

namespace proofline::ledger {
namespace {

std::string unhex(const std::string& hex) {
  std::string out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

// c2sp.org/signed-note, "Verifier keys", Example.
constexpr char kSpecVerifierKey[] =
    "example.com/foo+530d903a+AekyeRrm56hApGFkyQR4ZCbV54Id2LKaANYcrnKv3U2k";
constexpr char kSpecNote[] =
    "This is an example message.\n"
    "\n"
    "\xE2\x80\x94 example.com/foo "
    "Uw2QOkn8srV1yJGh2VYRlL1Tnagv1YEq6TfXppzi2ONncAlTgK7Ztg1ERYNZXsYjOBH3mFXmRKuwHjG1Yu72IneyaQM="
    "\n";

TEST(NoteTest, Base64MatchesRfc4648TestVectors) {
  const std::pair<const char*, const char*> vectors[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : vectors) {
    EXPECT_EQ(note::base64_encode(plain), encoded);
    std::string decoded;
    ASSERT_TRUE(note::base64_decode(encoded, &decoded)) << encoded;
    EXPECT_EQ(decoded, plain);
  }
  std::string ignored;
  for (const char* bad : {"Zg=", "Zh==", "Z===", "Zm9v\n", "Zm 9", "=Zm9"}) {
    EXPECT_FALSE(note::base64_decode(bad, &ignored)) << bad;
  }
}

TEST(NoteTest, Ed25519MatchesRfc8032TestVector1) {
  // RFC 8032 §7.1, TEST 1: the empty message.
  note::Signer signer;
  const std::string text =
      "PRIVATE+KEY+test+00000000+" +
      note::base64_encode(
          "\x01" + unhex("9d61b19deffd5a60ba844af492ec2cc44449c5697b326919703bac031cae7f60"));
  // The key hash in the text is checked, so compute it the way the spec defines it.
  const std::string public_key =
      unhex("d75a980182b10ab7d54bfed3c964073a0ee172f3daa62325af021a68f707511a");
  const Sha256Digest digest = sha256(std::string("test\n\x01", 6) + public_key);
  char id[9];
  std::snprintf(id, sizeof id, "%02x%02x%02x%02x", digest[0], digest[1], digest[2], digest[3]);
  const std::string with_id = "PRIVATE+KEY+test+" + std::string(id) + "+" + text.substr(26);
  ASSERT_TRUE(note::parse_signer(with_id, "k", &signer).ok());
  EXPECT_EQ(signer.public_key, public_key);
  EXPECT_EQ(signer.sign_raw(""),
            unhex("e5564300c360ac729086e2cc806e828a84877f1eb8e5d974d873e065224901555fb8821590a33bac"
                  "c61e39701cf9b46bd25bf5f0595bbe24655141438e7a100b"));
  EXPECT_FALSE(
      note::parse_signer("PRIVATE+KEY+test+00000000+" + text.substr(26), "k", &signer).ok());
}

TEST(NoteTest, SpecExampleKeyHashIsTheTruncatedSha256OfNameTypeAndKey) {
  note::Verifier verifier;
  ASSERT_TRUE(note::parse_verifier(kSpecVerifierKey, "vkey", &verifier).ok());
  EXPECT_EQ(verifier.name, "example.com/foo");
  EXPECT_EQ(verifier.id, 0x530d903au);
  const Sha256Digest digest = sha256("example.com/foo\n\x01" + verifier.public_key);
  EXPECT_EQ(verifier.id, static_cast<std::uint32_t>(digest[0]) << 24 | digest[1] << 16 |
                             digest[2] << 8 | digest[3]);
  EXPECT_EQ(verifier.text(), kSpecVerifierKey);
}

TEST(NoteTest, SpecExampleNoteVerifiesUnderSpecExampleKey) {
  note::Verifier verifier;
  ASSERT_TRUE(note::parse_verifier(kSpecVerifierKey, "vkey", &verifier).ok());
  note::Note parsed;
  ASSERT_TRUE(note::parse_note(kSpecNote, "note", &parsed).ok());
  EXPECT_EQ(parsed.text, "This is an example message.\n");
  ASSERT_EQ(parsed.signatures.size(), 1u);
  EXPECT_EQ(parsed.signatures[0].id, 0x530d903au);
  EXPECT_EQ(note::check(parsed, verifier), note::Check::kVerified);
  parsed.text = "This is an example massage.\n";
  EXPECT_EQ(note::check(parsed, verifier), note::Check::kBadSignature);
  verifier.id ^= 1;  // same name, other ID: an unknown key, ignored
  EXPECT_EQ(note::check(parsed, verifier), note::Check::kNoSignature);
}

TEST(NoteTest, TextIsSeparatedFromSignaturesByTheLastBlankLine) {
  // c2sp.org/signed-note's opening example: the text itself holds a blank line.
  const std::string quasimodo =
      "Ognuno sta solo sul cuor della terra\ntrafitto da un raggio di sole:\n\ned \xC3\xA8 subito "
      "sera.\n\n\xE2\x80\x94 quasimodo.example/salvatore "
      "NnugSzTjtVAewIS+Z/iJhUPeFDkO/"
      "5QQ2i5ddnGITLlC+EhfLW9oJKONrMouFSQU0xMcXxj99ihAQwaqP3ZekRwNtIc=\n";
  note::Note parsed;
  ASSERT_TRUE(note::parse_note(quasimodo, "n", &parsed).ok());
  EXPECT_EQ(parsed.text,
            "Ognuno sta solo sul cuor della terra\ntrafitto da un raggio di sole:\n\ned \xC3\xA8 "
            "subito sera.\n");
  EXPECT_EQ(parsed.signatures[0].name, "quasimodo.example/salvatore");
}

TEST(NoteTest, MalformedNotesAreRefusedNamingTheLine) {
  note::Note parsed;
  EXPECT_FALSE(note::parse_note("no signature\n", "n", &parsed).ok());
  EXPECT_FALSE(note::parse_note("text\n\nnot a signature\n", "n", &parsed).ok());
  EXPECT_FALSE(note::parse_note("te\txt\n\n\xE2\x80\x94 a AAAAAAA=\n", "n", &parsed).ok());
  const Status status = note::parse_note("text\n\n\xE2\x80\x94 a !!!!\n", "f.txt", &parsed);
  EXPECT_EQ(status.message().rfind("f.txt:3: ", 0), 0u) << status.message();
}

TEST(NoteTest, KeyNamesWithSpacesOrPlusAreRefused) {
  EXPECT_TRUE(note::valid_key_name("example.com/log42"));
  for (const char* bad : {"", "a b", "a+b",
                          "a\xC2\xA0"
                          "b",
                          "a\xE3\x80\x80"
                          "b"}) {
    EXPECT_FALSE(note::valid_key_name(bad)) << bad;
  }
}

TEST(NoteTest, GeneratedKeysRoundTripThroughTheirTexts) {
  note::Signer signer;
  ASSERT_TRUE(note::generate_signer("example.org/round-trip", &signer).ok());
  note::Signer reparsed;
  ASSERT_TRUE(note::parse_signer(signer.text(), "k", &reparsed).ok());
  EXPECT_EQ(reparsed.seed, signer.seed);
  note::Verifier verifier;
  ASSERT_TRUE(note::parse_verifier(signer.verifier().text(), "v", &verifier).ok());
  const std::string signed_note = note::sign("hello\n", signer);
  note::Note parsed;
  ASSERT_TRUE(note::parse_note(signed_note, "n", &parsed).ok());
  EXPECT_EQ(note::check(parsed, verifier), note::Check::kVerified);
  note::Signer other;
  ASSERT_TRUE(note::generate_signer("example.org/round-trip", &other).ok());
  EXPECT_EQ(note::check(parsed, other.verifier()), note::Check::kNoSignature);
}

// c2sp.org/tlog-checkpoint's example.
constexpr char kSpecCheckpointText[] =
    "example.com/behind-the-sofa\n20852163\nCsUYapGGPo4dkMgIAUqom/Xajj7h2fB2MPA3j2jxq2I=\n";

TEST(CheckpointTest, SpecExampleParsesAndFormatsBackToTheSameText) {
  CheckpointBody body;
  ASSERT_TRUE(parse_checkpoint_text(kSpecCheckpointText, "c", &body).ok());
  EXPECT_EQ(body.origin, "example.com/behind-the-sofa");
  EXPECT_EQ(body.size, 20852163u);
  std::string root;
  ASSERT_TRUE(note::base64_decode("CsUYapGGPo4dkMgIAUqom/Xajj7h2fB2MPA3j2jxq2I=", &root));
  EXPECT_EQ(std::string(body.root.begin(), body.root.end()), root);
  EXPECT_EQ(checkpoint_text(body), kSpecCheckpointText);
}

TEST(CheckpointTest, SizesWithLeadingZeroesOrNoRootAreRefused) {
  CheckpointBody body;
  EXPECT_FALSE(
      parse_checkpoint_text("o\n012\nCsUYapGGPo4dkMgIAUqom/Xajj7h2fB2MPA3j2jxq2I=\n", "c", &body)
          .ok());
  EXPECT_FALSE(parse_checkpoint_text("o\n12\nCsUY\n", "c", &body).ok());
  EXPECT_FALSE(parse_checkpoint_text("o\n12\n", "c", &body).ok());
  EXPECT_TRUE(
      parse_checkpoint_text("o\n0\nCsUYapGGPo4dkMgIAUqom/Xajj7h2fB2MPA3j2jxq2I=\n", "c", &body)
          .ok());
}

TEST(CheckpointTest, SpecCosignatureLineCarriesTheSpecTimestamp) {
  // c2sp.org/tlog-cosignature's example line, and the time of its example message.
  const std::string cosigned =
      std::string(kSpecCheckpointText) +
      "\n\xE2\x80\x94 example.com/behind-the-sofa "
      "Az3grlgtzPICa5OS8npVmf1Myq/5IZniMp+ZJurmRDeOoRDe4URYN7u5/"
      "Zhcyv2q1gGzGku9nTo+zyWE+xeMcTOAYQ8=\n"
      "\xE2\x80\x94 witness.example.com/w1 "
      "jWbPPwAAAABkGFDLEZMHwSRaJNiIDoe9DYn/zXcrtPHeolMI5OWXEhZCB9dlrDJsX3b2"
      "oyin1nPZqhf5nNo0xUe+mbIUBkBIfZ+qnA==\n";
  SignedCheckpoint checkpoint;
  ASSERT_TRUE(parse_signed_checkpoint(cosigned, "c", &checkpoint).ok());
  ASSERT_EQ(checkpoint.note.signatures.size(), 2u);
  const note::Signature& witness = checkpoint.note.signatures[1];
  EXPECT_EQ(witness.name, "witness.example.com/w1");
  ASSERT_EQ(witness.bytes.size(), 8u + 64u);
  std::uint64_t timestamp = 0;
  for (int i = 0; i < 8; ++i)
    timestamp = timestamp << 8 | static_cast<unsigned char>(witness.bytes[i]);
  EXPECT_EQ(timestamp, 1679315147u);
}

TEST(CheckpointTest, OwnCosignatureSignsTheSpecMessage) {
  note::Signer witness;
  ASSERT_TRUE(note::generate_signer("witness.example.com/w1", &witness).ok());
  const std::string line = note::cosignature_line(kSpecCheckpointText, witness, 1679315147);
  note::Note parsed;
  ASSERT_TRUE(note::parse_note(std::string(kSpecCheckpointText) + "\n" + line, "n", &parsed).ok());
  const note::Signature& signature = parsed.signatures[0];
  // Key ID with type 0x04, and the signed message exactly as the spec writes it.
  const note::Verifier cosigner = witness.cosignature_verifier();
  const Sha256Digest digest = sha256("witness.example.com/w1\n\x04" + witness.public_key);
  EXPECT_EQ(signature.id, static_cast<std::uint32_t>(digest[0]) << 24 | digest[1] << 16 |
                              digest[2] << 8 | digest[3]);
  const std::string message =
      "cosignature/v1\ntime 1679315147\nexample.com/behind-the-sofa\n20852163\n"
      "CsUYapGGPo4dkMgIAUqom/Xajj7h2fB2MPA3j2jxq2I=\n";
  EXPECT_TRUE(cosigner.verify_raw(message, signature.bytes.substr(8)));
  EXPECT_EQ(note::check(parsed, cosigner), note::Check::kVerified);
}

}  // namespace
}  // namespace proofline::ledger
