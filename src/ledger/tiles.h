#pragma once
// Static export of the ledger as a C2SP tlog-tiles tree (c2sp.org/tlog-tiles):
//   DIR/checkpoint                 the signed checkpoint
//   DIR/tile/L/N[.p/W]             hash tiles of height 8: MTH of 256^L leaves each
//   DIR/tile/entries/N[.p/W]       entry bundles: big-endian uint16 length ‖ leaf bytes
//   DIR/payload/N[.p/W]            (proofline) the payloads of bundle N: big-endian
//                                  uint32 length ‖ canonical payload; each one's
//                                  SHA-256 is the payload_sha256 of its leaf
// N is written in 3-digit groups, all but the last prefixed by 'x' (x001/x234/067).

#include <cstdint>
#include <string>

#include "src/ledger/checkpoint.h"
#include "src/ledger/ledger.h"

namespace proofline::ledger::tiles {

inline constexpr int kHeight = 8;
inline constexpr std::uint64_t kWidth = 256;

/// "x001/x234/067" for 1234067; "000" for 0.
std::string index_path(std::uint64_t index);
/// "tile/L/N" for a full tile (width 256), "tile/L/N.p/W" for a partial one.
std::string tile_path(int level, std::uint64_t index, std::uint64_t width);
/// "tile/entries/N[.p/W]".
std::string entries_path(std::uint64_t index, std::uint64_t width);
/// "payload/N[.p/W]".
std::string payloads_path(std::uint64_t index, std::uint64_t width);

struct ExportReport {
  std::uint64_t tiles = 0;
  std::uint64_t bundles = 0;
};

/// Writes the tiles of the tree of `checkpoint`'s size (whose root the caller has
/// checked) under `dir`, the checkpoint last.
Status export_tiles(Ledger& ledger, const SignedCheckpoint& checkpoint, const std::string& dir,
                    ExportReport* report);

}  // namespace proofline::ledger::tiles
