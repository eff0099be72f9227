#include "src/ledger/tiles.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

namespace proofline::ledger::tiles {
namespace {

std::string suffix(std::uint64_t width) {
  return width == kWidth ? "" : ".p/" + std::to_string(width);
}

void append_big_endian(std::uint64_t value, int bytes, std::string* out) {
  for (int shift = 8 * (bytes - 1); shift >= 0; shift -= 8) {
    out->push_back(static_cast<char>(value >> shift & 0xff));
  }
}

Status write_file(const std::string& dir, const std::string& relative, const std::string& bytes) {
  const std::filesystem::path path = std::filesystem::path(dir) / relative;
  std::error_code error;
  std::filesystem::create_directories(path.parent_path(), error);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return Status::io_error(path.string() + ": cannot write the tile");
  return Status::success();
}

void append_hash(const Hash& hash, std::string* out) {
  out->append(reinterpret_cast<const char*>(hash.data()), hash.size());
}

}  // namespace

std::string index_path(std::uint64_t index) {
  std::vector<unsigned> groups;
  do {
    groups.push_back(static_cast<unsigned>(index % 1000));
    index /= 1000;
  } while (index > 0);
  std::string path;
  for (std::size_t i = groups.size(); i-- > 0;) {
    char group[8];
    std::snprintf(group, sizeof group, "%s%03u", i == 0 ? "" : "x", groups[i]);
    path += group;
    if (i > 0) path += '/';
  }
  return path;
}

std::string tile_path(int level, std::uint64_t index, std::uint64_t width) {
  return "tile/" + std::to_string(level) + "/" + index_path(index) + suffix(width);
}

std::string entries_path(std::uint64_t index, std::uint64_t width) {
  return "tile/entries/" + index_path(index) + suffix(width);
}

std::string payloads_path(std::uint64_t index, std::uint64_t width) {
  return "payload/" + index_path(index) + suffix(width);
}

Status export_tiles(Ledger& ledger, const SignedCheckpoint& checkpoint, const std::string& dir,
                    ExportReport* report) {
  const std::uint64_t size = checkpoint.body.size;
  *report = ExportReport{};
  // Level 0, entry bundles and payloads: one pass over the entries.
  std::string leaves, bundle, payloads;
  std::uint64_t in_tile = 0;
  std::uint64_t tile_index = 0;
  Status status;
  std::uint64_t visited = 0;
  auto flush = [&]() {
    if (in_tile == 0) return;
    if (status.ok()) status = write_file(dir, tile_path(0, tile_index, in_tile), leaves);
    if (status.ok()) status = write_file(dir, entries_path(tile_index, in_tile), bundle);
    if (status.ok()) status = write_file(dir, payloads_path(tile_index, in_tile), payloads);
    report->tiles += 1;
    report->bundles += 1;
    leaves.clear();
    bundle.clear();
    payloads.clear();
    in_tile = 0;
    ++tile_index;
  };
  if (size > 0) {
    Status visit_status = ledger.for_each([&](const Entry& entry) {
      if (entry.seq >= size) return false;
      ++visited;
      const std::string bytes = entry_bytes(entry);
      append_hash(entry.leaf_hash, &leaves);
      append_big_endian(bytes.size(), 2, &bundle);
      bundle += bytes;
      append_big_endian(entry.payload.size(), 4, &payloads);
      payloads += entry.payload;
      if (++in_tile == kWidth) flush();
      return status.ok() && entry.seq + 1 < size;
    });
    if (!visit_status.ok()) return visit_status;
    flush();
    if (!status.ok()) return status;
    if (visited != size) {
      return Status::corruption(ledger.path() + ": fewer entries than the checkpoint's size " +
                                std::to_string(size));
    }
  }
  // Levels 1 and up: subtrees of height 8L, from the stored subtree hashes.
  for (int level = 1; level < 8 && (size >> (kHeight * level)) > 0; ++level) {
    const std::uint64_t count = size >> (kHeight * level);
    std::string tile;
    for (std::uint64_t i = 0; i < count; ++i) {
      Hash hash{};
      status = ledger.subtree_hash(kHeight * level, i, &hash);
      if (!status.ok()) return status;
      append_hash(hash, &tile);
      const std::uint64_t width = i % kWidth + 1;
      if (width == kWidth || i + 1 == count) {
        status = write_file(dir, tile_path(level, i / kWidth, width), tile);
        if (!status.ok()) return status;
        report->tiles += 1;
        tile.clear();
      }
    }
  }
  return write_file(dir, "checkpoint", checkpoint.note_text);
}

}  // namespace proofline::ledger::tiles
