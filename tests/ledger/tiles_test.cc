// The tlog-tiles export against c2sp.org/tlog-tiles: its path rules, its example
// of a tree of 70 000 entries, and a client's reading of the files (hashes
// recomputed here from RFC 9162's MTH, entries and payloads from their bundles).
#include "src/ledger/tiles.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "src/common/sha256.h"
#include "src/ledger/checkpoint.h"
#include "src/ledger/merkle.h"
#include "src/ledger/note.h"
#include "tests/ledger/ledger_test_util.h"

namespace proofline::ledger {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<Hash> hashes_of(const std::string& tile) {
  std::vector<Hash> out(tile.size() / 32);
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::copy(tile.begin() + 32 * i, tile.begin() + 32 * (i + 1), out[i].begin());
  }
  return out;
}

TEST(TilesTest, IndexPathsFollowTheSpecsGrouping) {
  EXPECT_EQ(tiles::index_path(1234067), "x001/x234/067");  // the spec's example
  EXPECT_EQ(tiles::index_path(0), "000");
  EXPECT_EQ(tiles::index_path(999), "999");
  EXPECT_EQ(tiles::index_path(1000), "x001/000");
  EXPECT_EQ(tiles::tile_path(0, 273, 112), "tile/0/273.p/112");
  EXPECT_EQ(tiles::tile_path(2, 0, 256), "tile/2/000");
  EXPECT_EQ(tiles::entries_path(1234067, 1), "tile/entries/x001/x234/067.p/1");
}

TEST(TilesTest, TreeOfSeventyThousandHasTheSpecsTiles) {
  testing::TempDir dir;
  auto signer = std::make_shared<note::Signer>();
  ASSERT_TRUE(note::generate_signer("example.org/tiles", signer.get()).ok());
  Options options;
  options.signer = signer;
  auto ledger = testing::open_ledger(dir.file("l.db"), options);
  constexpr int kSize = 70000;
  for (int start = 0; start < kSize; start += 10000) {
    std::vector<NewEntry> batch;
    for (int i = start; i < start + 10000; ++i) batch.push_back(testing::verdict("c", i));
    ASSERT_LEDGER_OK(ledger->append_batch(batch, nullptr));
  }
  StoredCheckpoint stored;
  ASSERT_LEDGER_OK(ledger->sign_checkpoint(&stored));
  SignedCheckpoint checkpoint;
  ASSERT_LEDGER_OK(parse_signed_checkpoint(stored.note, "c", &checkpoint));
  const fs::path out = dir.file("tiles");
  tiles::ExportReport report;
  ASSERT_LEDGER_OK(tiles::export_tiles(*ledger, checkpoint, out.string(), &report));

  // "273 full level 0 tiles, one partial level 0 tile of width 112, one full level 1
  // tile, one partial level 1 tile of width 17, and one partial level 2 tile of width 1."
  std::vector<std::string> level0;
  for (const auto& file : fs::recursive_directory_iterator(out / "tile" / "0")) {
    if (file.is_regular_file()) level0.push_back(fs::relative(file.path(), out / "tile" / "0"));
  }
  EXPECT_EQ(level0.size(), 274u);
  EXPECT_TRUE(fs::exists(out / "tile/0/272"));
  EXPECT_TRUE(fs::exists(out / "tile/0/273.p/112"));
  EXPECT_FALSE(fs::exists(out / "tile/0/273"));
  EXPECT_EQ(fs::file_size(out / "tile/1/000"), 8192u);
  EXPECT_EQ(fs::file_size(out / "tile/1/001.p/17"), 17u * 32);
  EXPECT_EQ(fs::file_size(out / "tile/2/000.p/1"), 32u);
  EXPECT_FALSE(fs::exists(out / "tile/3"));
  EXPECT_EQ(slurp(out / "checkpoint"), stored.note);

  // A client: leaf hashes from the entry bundles, checked against level 0, payloads
  // against the hash each leaf commits to, and the root from MTH of all leaves.
  std::vector<Hash> leaves;
  for (std::uint64_t n = 0; n <= 273; ++n) {
    const std::uint64_t width = n < 273 ? 256 : 112;
    const std::string bundle = slurp(out / tiles::entries_path(n, width));
    const std::string payloads = slurp(out / tiles::payloads_path(n, width));
    const std::vector<Hash> tile = hashes_of(slurp(out / tiles::tile_path(0, n, width)));
    ASSERT_EQ(tile.size(), width);
    std::size_t at = 0;
    std::size_t payload_at = 0;
    for (std::uint64_t i = 0; i < width; ++i) {
      const std::size_t length =
          static_cast<unsigned char>(bundle[at]) << 8 | static_cast<unsigned char>(bundle[at + 1]);
      const std::string entry = bundle.substr(at + 2, length);
      at += 2 + length;
      const Hash leaf = sha256(std::string(1, '\0') + entry);
      ASSERT_EQ(leaf, tile[i]) << n << "/" << i;
      leaves.push_back(leaf);
      std::size_t payload_length = 0;
      for (int b = 0; b < 4; ++b) {
        payload_length = payload_length << 8 | static_cast<unsigned char>(payloads[payload_at + b]);
      }
      const std::string payload = payloads.substr(payload_at + 4, payload_length);
      payload_at += 4 + payload_length;
      const nlohmann::json fields = nlohmann::json::parse(entry);
      ASSERT_EQ(fields["payload_sha256"], sha256_hex(payload));
      ASSERT_EQ(fields["seq"], n * 256 + i);
    }
    EXPECT_EQ(at, bundle.size());
    EXPECT_EQ(payload_at, payloads.size());
  }
  ASSERT_EQ(leaves.size(), static_cast<std::size_t>(kSize));
  EXPECT_EQ(merkle::root(leaves), checkpoint.body.root);
  // Level 1 holds MTH of each full level-0 tile; level 2 of each 65 536 leaves.
  const std::vector<Hash> level1 = hashes_of(slurp(out / "tile/1/000"));
  for (std::size_t i = 0; i < 256; i += 51) {
    EXPECT_EQ(level1[i], merkle::root(&leaves[256 * i], 256)) << i;
  }
  const std::vector<Hash> level1_partial = hashes_of(slurp(out / "tile/1/001.p/17"));
  EXPECT_EQ(level1_partial[16], merkle::root(&leaves[256 * (256 + 16)], 256));
  EXPECT_EQ(hashes_of(slurp(out / "tile/2/000.p/1"))[0], merkle::root(&leaves[0], 65536));
}

}  // namespace
}  // namespace proofline::ledger
