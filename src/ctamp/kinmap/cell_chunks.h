#pragma once

// The lazy check of a memory-mapped map file of format version 4 (docs/formats/kinmap.md):
// each map's cells come in chunks of a fixed number of cells, each with its own XXH3-64 in the
// file's header, and a chunk is hashed and its cells checked the first time a reader needs it.
// A process that reads a few maps (one filtering) so touches, hashes and checks only those
// parts of the file. Internal to the kinmap module.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ctamp {

/// Checks the cells of a mapped version-4 file chunk by chunk, once each. Thread-safe: the
/// readers of a shared KinematicMaps call Require from any thread; a chunk checked twice at
/// once is checked twice, with the same answer.
class CellChunks {
 public:
  /// Where one map's arrays lie in the mapping, and its first chunk's index in the table.
  struct MapCells {
    const std::uint8_t* reachable = nullptr;
    const float* gamma_min = nullptr;
    const float* gamma_max = nullptr;
    std::size_t cells = 0;
    std::size_t first_chunk = 0;
    std::uint32_t reachable_count = 0;  ///< as the header states it
    std::string name;                   ///< "left top/Oz1", for messages
  };

  /// @param file names the file in messages.
  /// @param base the start of the mapping (offsets in messages are from it).
  /// @param hashes one XXH3-64 per chunk, in the order of `maps` and their chunks; checked by
  ///        the caller (the header's checksum covers them).
  /// @param data_begin, data_end the bytes of the arrays and the zero padding between them.
  /// @param keeper owns the mapping (null when the bytes outlive the checker otherwise).
  CellChunks(std::string file, const char* base, std::size_t chunk_cells,
             std::vector<MapCells> maps, const std::uint64_t* hashes, const char* data_begin,
             const char* data_end, std::shared_ptr<const void> keeper);

  /// The number of chunks of a map of `cells` cells.
  static std::size_t ChunkCount(std::size_t cells, std::size_t chunk_cells) {
    return (cells + chunk_cells - 1) / chunk_cells;
  }
  /// XXH3-64 of the chunk's bytes of the three arrays (reachable, gamma_min, gamma_max)
  /// concatenated: what the file stores for cells [first, first + count).
  static std::uint64_t ChunkHash(const std::uint8_t* reachable, const float* gamma_min,
                                 const float* gamma_max, std::size_t first, std::size_t count);

  /// Makes sure cells [first, last] of map `map` (index into `maps`) were checked: their chunks'
  /// hashes match and every cell is valid (flag 0 or 1, arc finite and ordered).
  /// @throws InputError naming the file, the map, the chunk and its bytes when not.
  void Require(std::size_t map, std::size_t first, std::size_t last) const {
    const MapCells& m = maps_[map];
    const std::size_t begin = m.first_chunk + first / chunk_cells_;
    const std::size_t end = m.first_chunk + last / chunk_cells_;
    for (std::size_t c = begin; c <= end; ++c) {
      if (checked_[c].load(std::memory_order_acquire) == 0) Check(map, c - m.first_chunk);
    }
  }
  /// Require of every cell of every map, then the header's reachable counts and the padding
  /// between the arrays (zero): every byte of the file is then checked.
  /// @throws InputError as Require, or naming the map whose count differs or the padding byte.
  void RequireAll() const;

 private:
  void Check(std::size_t map, std::size_t chunk) const;

  std::string file_;
  const char* base_;
  std::size_t chunk_cells_;
  std::vector<MapCells> maps_;
  const std::uint64_t* hashes_;
  const char* data_begin_;
  const char* data_end_;
  std::shared_ptr<const void> keeper_;
  // 1 once a chunk's hash and cells were found good.
  std::unique_ptr<std::atomic<std::uint8_t>[]> checked_;
};

/// Every cell's flag is 0 or 1 and its arc finite and ordered, over `count` cells: the number
/// of reachable cells, or -1 when some cell is invalid. Branch-free, so that it vectorises.
std::int64_t CheckCells(const std::uint8_t* reachable, const float* gamma_min,
                        const float* gamma_max, std::size_t count);

}  // namespace ctamp
