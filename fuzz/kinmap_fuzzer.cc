// Fuzz target of the kinematic-map reader (KinematicMaps::Parse, src/ctamp/kinmap). Contract:
// any bytes load or throw InputError; anything else (a crash, another exception, a huge
// allocation) is a bug (docs/RELIABILITY.md, "Fuzzing").
//
// A mutated file almost never keeps its declared size and checksum right, so the body parser
// behind them would hardly be reached: each input is also read a second time with the size
// field and the checksum (version 2: CRC-32 at the end; 3: XXH3-64 at the end; 4: XXH3-64 of
// the header, after it) rewritten to match (docs/formats/kinmap.md). Version 4's checksums of
// the cells' chunks are left as they are: Parse checks them all, and a mutated chunk is refused
// there.

#include <zlib.h>

#define XXH_INLINE_ALL
#include <xxhash.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "ctamp/common/error.h"
#include "ctamp/kinmap/kinematic_maps.h"

namespace {

constexpr std::size_t kVersionOffset = 8;      // after the magic
constexpr std::size_t kSizeOffset = 12;        // after the magic (8) and the version (4)
constexpr std::size_t kHeaderSizeOffset = 20;  // version 4: after the file size

void ParseOrInputError(const std::string& bytes) {
  try {
    (void)ctamp::KinematicMaps::Parse(bytes, "fuzz.ctkm");
  } catch (const ctamp::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  ParseOrInputError(bytes);
  std::uint32_t version = 0;
  if (bytes.size() >= kSizeOffset) std::memcpy(&version, bytes.data() + kVersionOffset, 4);
  const std::size_t checksum_bytes = version == 2 ? 4 : 8;
  if (bytes.size() < kSizeOffset + sizeof(std::uint64_t) + checksum_bytes) return 0;
  const std::uint64_t total = bytes.size();
  std::memcpy(bytes.data() + kSizeOffset, &total, sizeof(total));
  std::size_t body = bytes.size() - checksum_bytes;
  if (version == 4) {
    std::uint64_t header = 0;
    if (bytes.size() >= kHeaderSizeOffset + 8) {
      std::memcpy(&header, bytes.data() + kHeaderSizeOffset, sizeof(header));
    }
    if (header < kHeaderSizeOffset + 8 || header > bytes.size() - 8) return 0;
    body = header;
  }
  if (version == 2) {
    const auto crc = static_cast<std::uint32_t>(
        crc32_z(crc32_z(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), body));
    std::memcpy(bytes.data() + body, &crc, sizeof(crc));
  } else {
    const std::uint64_t hash = XXH3_64bits(bytes.data(), body);
    std::memcpy(bytes.data() + body, &hash, sizeof(hash));
  }
  ParseOrInputError(bytes);
  return 0;
}
