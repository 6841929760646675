#include "ctamp/kinmap/cell_chunks.h"

#include <algorithm>
#include <cstring>

#include "ctamp/common/error.h"
#include "ctamp/kinmap/binary_io.h"

#define XXH_INLINE_ALL
#include <xxhash.h>

namespace ctamp {

std::int64_t CheckCells(const std::uint8_t* reachable, const float* gamma_min,
                        const float* gamma_max, std::size_t count) {
  // Far above any unwrapped angle, and below infinity (NaN fails every comparison).
  constexpr float kMaxAngle = 1e6f;
  std::uint32_t reachable_cells = 0;
  std::uint8_t flag_bits = 0;
  bool arcs_ok = true;
  for (std::size_t c = 0; c < count; ++c) {
    reachable_cells += reachable[c];
    flag_bits |= reachable[c];
    arcs_ok &=
        (gamma_min[c] >= -kMaxAngle) & (gamma_max[c] <= kMaxAngle) & (gamma_min[c] <= gamma_max[c]);
  }
  if (flag_bits > 1 || !arcs_ok) return -1;
  return reachable_cells;
}

CellChunks::CellChunks(std::string file, const char* base, std::size_t chunk_cells,
                       std::vector<MapCells> maps, const std::uint64_t* hashes,
                       const char* data_begin, const char* data_end,
                       std::shared_ptr<const void> keeper)
    : file_(std::move(file)),
      base_(base),
      chunk_cells_(chunk_cells),
      maps_(std::move(maps)),
      hashes_(hashes),
      data_begin_(data_begin),
      data_end_(data_end),
      keeper_(std::move(keeper)) {
  std::size_t chunks = 0;
  for (const MapCells& m : maps_) chunks += ChunkCount(m.cells, chunk_cells_);
  checked_ = std::make_unique<std::atomic<std::uint8_t>[]>(chunks);
  for (std::size_t c = 0; c < chunks; ++c) checked_[c].store(0, std::memory_order_relaxed);
}

std::uint64_t CellChunks::ChunkHash(const std::uint8_t* reachable, const float* gamma_min,
                                    const float* gamma_max, std::size_t first, std::size_t count) {
  XXH3_state_t state;
  XXH3_INITSTATE(&state);
  XXH3_64bits_reset(&state);
  XXH3_64bits_update(&state, reachable + first, count);
  XXH3_64bits_update(&state, gamma_min + first, count * sizeof(float));
  XXH3_64bits_update(&state, gamma_max + first, count * sizeof(float));
  return XXH3_64bits_digest(&state);
}

void CellChunks::Check(std::size_t map, std::size_t chunk) const {
  const MapCells& m = maps_[map];
  const std::size_t first = chunk * chunk_cells_;
  const std::size_t count = std::min(chunk_cells_, m.cells - first);
  const std::size_t index = m.first_chunk + chunk;
  std::uint64_t stored;
  std::memcpy(&stored, hashes_ + index, sizeof(stored));
  const std::uint64_t computed = ChunkHash(m.reachable, m.gamma_min, m.gamma_max, first, count);
  // Where the chunk lies: its flags, then its part of each angle array.
  const auto where = [&] {
    const auto offset = [&](const void* p) {
      return std::to_string(static_cast<const char*>(p) - base_);
    };
    return "chunk " + std::to_string(chunk) + " of map " + m.name + " (cells " +
           std::to_string(first) + "-" + std::to_string(first + count - 1) + ", bytes " +
           offset(m.reachable + first) + ", " + offset(m.gamma_min + first) + " and " +
           offset(m.gamma_max + first) + " on)";
  };
  if (stored != computed) {
    throw InputError(file_, 0, "checksum",
                     "checksum mismatch in " + where() + " (stored " + binary_io::Hex(stored) +
                         ", computed " + binary_io::Hex(computed) + "): the file is corrupted");
  }
  if (CheckCells(m.reachable + first, m.gamma_min + first, m.gamma_max + first, count) < 0) {
    throw InputError(file_, 0, "cells",
                     "a reachable flag is neither 0 nor 1, or an arc is invalid, in " + where());
  }
  checked_[index].store(1, std::memory_order_release);
}

void CellChunks::RequireAll() const {
  for (std::size_t i = 0; i < maps_.size(); ++i) {
    const MapCells& m = maps_[i];
    if (m.cells == 0) continue;
    Require(i, 0, m.cells - 1);
    const std::int64_t reachable = CheckCells(m.reachable, m.gamma_min, m.gamma_max, m.cells);
    if (reachable != m.reachable_count) {
      throw InputError(file_, 0, "reachable_count",
                       "map " + m.name + " states " + std::to_string(m.reachable_count) +
                           " reachable cells but has " + std::to_string(reachable));
    }
  }
  // The padding before each array.
  const char* pos = data_begin_;
  const auto padding_to = [&](const void* array, std::size_t bytes) {
    for (; pos < static_cast<const char*>(array); ++pos) {
      if (*pos != '\0') {
        throw InputError(file_, 0, "padding",
                         "padding byte " + std::to_string(pos - base_) + " is not zero");
      }
    }
    pos += bytes;
  };
  for (const MapCells& m : maps_) {
    padding_to(m.reachable, m.cells);
    padding_to(m.gamma_min, m.cells * sizeof(float));
    padding_to(m.gamma_max, m.cells * sizeof(float));
  }
  CTAMP_DEMAND(pos == data_end_);
}

}  // namespace ctamp
