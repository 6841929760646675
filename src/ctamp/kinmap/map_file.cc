// KinematicMaps::Save and ::Load: the binary map file of docs/formats/kinmap.md.

#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <sstream>

#include "ctamp/common/atomic_file.h"
#include "ctamp/common/error.h"
#include "ctamp/kinmap/binary_io.h"
#include "ctamp/kinmap/cell_chunks.h"
#include "ctamp/kinmap/kinematic_maps.h"

namespace ctamp {
namespace {

using binary_io::Crc32;
using binary_io::Hex;
using binary_io::MappedFile;
using binary_io::Reader;
using binary_io::Writer;
using binary_io::Xxh3;

static_assert(std::endian::native == std::endian::little,
              "the map file is little-endian and written with memcpy");

constexpr char kMagic[8] = {'C', 'T', 'K', 'I', 'N', 'M', 'A', 'P'};
// magic, version, file size.
constexpr std::size_t kFixedHeaderBytes = 8 + 4 + 8;
// Version 2 ends in a CRC-32 (zlib), version 3 in an XXH3-64 (xxHash): the same bytes before.
constexpr std::uint32_t kCrc32Version = 2;
constexpr std::uint32_t kWholeXxh3Version = 3;
std::size_t ChecksumBytes(std::uint32_t version) { return version == kCrc32Version ? 4 : 8; }
// Versions 3 and 4 start every cell array at a multiple of 8 bytes from the start of the file.
constexpr std::size_t kArrayAlignment = 8;
// Version 4: the header's size follows the file size; the cell arrays start at a multiple of 64
// bytes after the header's checksum.
constexpr std::size_t kV4FixedHeaderBytes = kFixedHeaderBytes + 8;
constexpr std::size_t kDataAlignment = 64;
// Cells per checksummed chunk (Save); a reader takes the file's value, within the limits.
constexpr std::uint32_t kChunkCells = 4096;
constexpr std::uint32_t kMaxChunkCells = 1 << 24;

std::size_t AlignUp(std::size_t n, std::size_t alignment) {
  return (n + alignment - 1) / alignment * alignment;
}
// Sanity limits on header counts, so that a corrupted count cannot ask for gigabytes.
constexpr std::uint32_t kMaxPairs = 1024;
constexpr int kMaxCellsPerAxis = 4096;
// Cells of one arm's grid: far above any real map (2 m of reach at 1 cm is 8e6 cells), and
// small enough that cell counts and indices stay ints.
constexpr std::int64_t kMaxCellsPerGrid = std::int64_t{1} << 26;
// Below the smallest step a build writes (2π / ceil(2π / 0.001), build_maps.cc), and large
// enough that the sample count 2π / step is an int.
constexpr double kMinAngleStep = 1e-4;

}  // namespace

void KinematicMaps::Save(const std::filesystem::path& path) const {
  // Maps loaded lazily are checked whole first: a corrupted cell is never saved with a fresh
  // checksum.
  VerifyAll();
  Writer w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.Put(kKinmapFormatVersion);
  w.Put(std::uint64_t{0});  // the file size, filled in below
  w.Put(std::uint64_t{0});  // the header size, filled in below
  w.PutString(robot_name_);
  w.PutString(robot_identity_);
  w.Put(resolution_);
  w.Put(angle_step_);
  w.Put(static_cast<std::uint32_t>(AngleSampleCount(angle_step_)));
  w.Put(build_time_s_);
  w.Put(static_cast<std::uint32_t>(pairs_.size()));
  for (const MapPair& p : pairs_) {
    w.PutString(p.name);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) w.Put(p.R_p(r, c));
    }
    for (int r = 0; r < 3; ++r) w.Put(p.axis[r]);
  }
  std::vector<std::uint64_t> hashes;
  for (const ArmMaps& a : arms_) {
    for (int d = 0; d < 3; ++d) w.Put(static_cast<std::int32_t>(a.grid.origin[d]));
    for (int d = 0; d < 3; ++d) w.Put(static_cast<std::int32_t>(a.grid.size[d]));
    for (int d = 0; d < 3; ++d) w.Put(a.p_W_shoulder[d]);
    w.Put(a.reach);
    for (const KinematicMap& m : a.maps) {
      w.Put(static_cast<std::uint32_t>(m.ReachableCount()));
      for (std::size_t first = 0; first < m.reachable.size(); first += kChunkCells) {
        hashes.push_back(
            CellChunks::ChunkHash(m.reachable.data(), m.gamma_min.data(), m.gamma_max.data(), first,
                                  std::min<std::size_t>(kChunkCells, m.reachable.size() - first)));
      }
    }
  }
  w.Put(kChunkCells);
  w.Put(static_cast<std::uint64_t>(hashes.size()));
  w.PadTo(kArrayAlignment);
  w.PutArray(hashes);
  std::string& bytes = w.bytes();
  const std::uint64_t header = bytes.size();
  std::memcpy(bytes.data() + kFixedHeaderBytes, &header, sizeof(header));
  w.Put(std::uint64_t{0});  // the header's checksum, filled in below
  w.PadTo(kDataAlignment);
  // Each array starts at a multiple of 8 bytes, so that a mapped file is used in place.
  for (const ArmMaps& a : arms_) {
    for (const KinematicMap& m : a.maps) {
      w.PadTo(kArrayAlignment);
      w.PutArray(m.reachable.data(), m.reachable.size());
      w.PadTo(kArrayAlignment);
      w.PutArray(m.gamma_min.data(), m.gamma_min.size());
      w.PadTo(kArrayAlignment);
      w.PutArray(m.gamma_max.data(), m.gamma_max.size());
    }
  }
  const std::uint64_t total = bytes.size();
  std::memcpy(bytes.data() + 12, &total, sizeof(total));
  // The file size is part of the header's checksum.
  const std::uint64_t header_hash = Xxh3(bytes.data(), header);
  std::memcpy(bytes.data() + header, &header_hash, sizeof(header_hash));
  WriteFileAtomically(path, bytes);
}

KinematicMaps KinematicMaps::Load(const std::filesystem::path& path,
                                  std::string_view expected_identity) {
  RequireInputFile(path, "kinematic map");
  auto mapped = std::make_shared<const MappedFile>(path, "kinematic map");
  return FromBytes(mapped->bytes(), path, expected_identity, mapped);
}

KinematicMaps KinematicMaps::Parse(std::string_view data, const std::filesystem::path& path,
                                   std::string_view expected_identity) {
  // The arrays are read in place while checked: from an 8-aligned copy when `data` is not.
  if (reinterpret_cast<std::uintptr_t>(data.data()) % kArrayAlignment != 0) {
    const std::string aligned(data);
    return FromBytes(aligned, path, expected_identity, nullptr);
  }
  return FromBytes(data, path, expected_identity, nullptr);
}

KinematicMaps KinematicMaps::FromBytes(std::string_view data, const std::filesystem::path& path,
                                       std::string_view expected_identity,
                                       std::shared_ptr<const void> keeper) {
  const std::string file = path.string();
  if (data.size() < sizeof(kMagic) || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0) {
    throw InputError(file, 0, "magic", "not a ctamp kinematic map file (bad magic)");
  }
  if (data.size() < kFixedHeaderBytes) {
    throw InputError(file, 0, "header",
                     "truncated at byte " + std::to_string(data.size()) + " (the header has " +
                         std::to_string(kFixedHeaderBytes) + " bytes)");
  }
  std::uint32_t version;
  std::memcpy(&version, data.data() + 8, sizeof(version));
  if (version != kKinmapFormatVersion && version != kWholeXxh3Version && version != kCrc32Version) {
    throw InputError(file, 0, "version",
                     "format version " + std::to_string(version) +
                         " not supported (this ctamp reads versions 2 to " +
                         std::to_string(kKinmapFormatVersion) +
                         "); rebuild with `ctamp kinmap build`");
  }
  const bool chunked = version == kKinmapFormatVersion;
  // Versions 2 and 3: one checksum at the end over everything before. Version 4: one over the
  // header (which holds the chunks' checksums), right after it.
  const std::size_t checksum_bytes = ChecksumBytes(version);
  const std::size_t min_size =
      chunked ? kV4FixedHeaderBytes + 8 : kFixedHeaderBytes + checksum_bytes;
  std::uint64_t declared;
  std::memcpy(&declared, data.data() + 12, sizeof(declared));
  if (data.size() < declared) {
    throw InputError(file, 0, "size",
                     "truncated at byte " + std::to_string(data.size()) + " (the header declares " +
                         std::to_string(declared) + " bytes)");
  }
  if (data.size() > declared || declared < min_size) {
    throw InputError(file, 0, "size",
                     "file has " + std::to_string(data.size()) + " bytes but the header declares " +
                         std::to_string(declared));
  }
  std::size_t checked = data.size() - checksum_bytes;  // the bytes the checksum covers
  if (chunked) {
    std::uint64_t header;
    std::memcpy(&header, data.data() + kFixedHeaderBytes, sizeof(header));
    if (header < kV4FixedHeaderBytes || header > data.size() - 8) {
      throw InputError(file, 0, "header_size",
                       "header of " + std::to_string(header) + " bytes in a file of " +
                           std::to_string(data.size()));
    }
    checked = header;
  }
  std::uint64_t stored = 0;
  std::memcpy(&stored, data.data() + checked, checksum_bytes);
  const std::uint64_t computed =
      version == kCrc32Version ? Crc32(data.data(), checked) : Xxh3(data.data(), checked);
  if (stored != computed) {
    throw InputError(file, 0, "checksum",
                     std::string("checksum mismatch") + (chunked ? " in the header" : "") +
                         " (stored " + Hex(stored) + ", computed " + Hex(computed) +
                         "): the file is corrupted");
  }

  // The checksum holds, so what follows can only fail for a file written by a broken writer;
  // still every count and value is checked.
  Reader r(file, data);
  r.GetArray<char>(chunked ? kV4FixedHeaderBytes : kFixedHeaderBytes, "header");
  std::string robot_name = r.GetString("robot_name");
  std::string identity = r.GetString("robot_identity");
  const double resolution = r.GetFinite("resolution");
  if (!(resolution > 0)) r.Fail("resolution", "must be positive");
  const double angle_step = r.GetFinite("angle_step");
  if (!(angle_step >= kMinAngleStep && angle_step <= 2 * std::numbers::pi)) {
    r.Fail("angle_step", "out of range");
  }
  const auto samples = r.Get<std::uint32_t>("angle_samples");
  if (static_cast<int>(samples) != AngleSampleCount(angle_step)) {
    r.Fail("angle_samples", "does not match angle_step");
  }
  const double build_time_s = r.GetFinite("build_time_s");
  const auto pair_count = r.Get<std::uint32_t>("pair_count");
  if (pair_count == 0 || pair_count > kMaxPairs) r.Fail("pair_count", "out of range");
  std::vector<MapPair> pairs(pair_count);
  for (MapPair& p : pairs) {
    p.name = r.GetString("pair.name");
    for (int row = 0; row < 3; ++row) {
      for (int c = 0; c < 3; ++c) p.R_p(row, c) = r.GetFinite("pair.R_p");
    }
    for (int row = 0; row < 3; ++row) p.axis[row] = r.GetFinite("pair.axis");
    if (!(p.R_p.transpose() * p.R_p).isIdentity(1e-9) || std::abs(p.axis.norm() - 1) > 1e-9) {
      r.Fail("pair." + p.name, "template frame not orthonormal or axis not a unit vector");
    }
  }
  // Reads a map's three arrays at the reader's position (each after its padding): views of
  // the mapped file when there is one, else copies. Versions 3 and 4 only. Returns where they
  // lie in `data`.
  struct Arrays {
    const std::uint8_t* reachable;
    const float* gamma_min;
    const float* gamma_max;
  };
  const auto read_arrays = [&](std::size_t n, KinematicMap* m, bool check_padding) {
    const auto array = [&](auto* tag, const char* field,
                           CellArray<std::remove_cv_t<std::remove_pointer_t<decltype(tag)>>>* out) {
      using T = std::remove_cv_t<std::remove_pointer_t<decltype(tag)>>;
      if (check_padding) {
        r.SkipPadding(kArrayAlignment, field);
      } else {
        r.GetView<char>((kArrayAlignment - r.pos() % kArrayAlignment) % kArrayAlignment, field);
      }
      const T* view = r.GetView<T>(n, field);
      *out = keeper ? CellArray<T>(view, n, keeper) : CellArray<T>(std::vector<T>(view, view + n));
      return view;
    };
    Arrays where;
    where.reachable = array(static_cast<std::uint8_t*>(nullptr), "reachable", &m->reachable);
    where.gamma_min = array(static_cast<float*>(nullptr), "gamma_min", &m->gamma_min);
    where.gamma_max = array(static_cast<float*>(nullptr), "gamma_max", &m->gamma_max);
    return where;
  };
  std::array<ArmMaps, 2> arms;
  std::vector<std::uint32_t> counts;
  for (ArmMaps& a : arms) {
    a.grid.resolution = resolution;
    for (int d = 0; d < 3; ++d) a.grid.origin[d] = r.Get<std::int32_t>("grid.origin");
    for (int d = 0; d < 3; ++d) {
      a.grid.size[d] = r.Get<std::int32_t>("grid.size");
      if (a.grid.size[d] < 1 || a.grid.size[d] > kMaxCellsPerAxis)
        r.Fail("grid.size", "out of range");
    }
    const std::int64_t cells = std::int64_t{a.grid.size[0]} * a.grid.size[1] * a.grid.size[2];
    if (cells > kMaxCellsPerGrid) {
      r.Fail("grid.size", std::to_string(cells) + " cells, more than the limit of " +
                              std::to_string(kMaxCellsPerGrid));
    }
    for (int d = 0; d < 3; ++d) a.p_W_shoulder[d] = r.GetFinite("shoulder");
    a.reach = r.GetFinite("reach");
    const auto n = static_cast<std::size_t>(a.grid.CellCount());
    a.maps.resize(pair_count);
    for (KinematicMap& m : a.maps) {
      const auto count = r.Get<std::uint32_t>("reachable_count");
      if (chunked) {
        counts.push_back(count);  // the arrays follow the header
        continue;
      }
      if (version == kCrc32Version) {
        m.reachable = r.GetArray<std::uint8_t>(n, "reachable");
        m.gamma_min = r.GetArray<float>(n, "gamma_min");
        m.gamma_max = r.GetArray<float>(n, "gamma_max");
      } else {
        read_arrays(n, &m, true);
      }
      const std::int64_t actual =
          CheckCells(m.reachable.data(), m.gamma_min.data(), m.gamma_max.data(), n);
      if (actual < 0) r.Fail("cells", "a reachable flag is neither 0 nor 1, or an arc is invalid");
      if (actual != count) r.Fail("reachable_count", "does not match the cells");
    }
  }
  std::shared_ptr<const CellChunks> chunks;
  if (chunked) {
    const auto chunk_cells = r.Get<std::uint32_t>("chunk_cells");
    if (chunk_cells == 0 || chunk_cells > kMaxChunkCells) r.Fail("chunk_cells", "out of range");
    const auto chunk_count = r.Get<std::uint64_t>("chunk_count");
    std::size_t expected_chunks = 0;
    for (const ArmMaps& a : arms) {
      expected_chunks += pair_count * CellChunks::ChunkCount(a.grid.CellCount(), chunk_cells);
    }
    if (chunk_count != expected_chunks) r.Fail("chunk_count", "does not match the grids");
    r.SkipPadding(kArrayAlignment, "chunk_checksums");
    const std::uint64_t* hashes = r.GetView<std::uint64_t>(chunk_count, "chunk_checksums");
    if (r.pos() != checked) r.Fail("header_size", "does not match the header's fields");
    r.GetArray<char>(8, "header_checksum");
    const std::size_t data_start = AlignUp(r.pos(), kDataAlignment);
    r.SkipPadding(kDataAlignment, "data");
    std::vector<CellChunks::MapCells> cells;
    std::size_t first_chunk = 0;
    for (int a = 0; a < 2; ++a) {
      const auto n = static_cast<std::size_t>(arms[a].grid.CellCount());
      for (std::uint32_t p = 0; p < pair_count; ++p) {
        KinematicMap& m = arms[a].maps[p];
        const Arrays where = read_arrays(n, &m, false);
        cells.push_back({.reachable = where.reachable,
                         .gamma_min = where.gamma_min,
                         .gamma_max = where.gamma_max,
                         .cells = n,
                         .first_chunk = first_chunk,
                         .reachable_count = counts[a * pair_count + p],
                         .name = std::string(ToString(static_cast<Arm>(a))) + " " + pairs[p].name});
        first_chunk += CellChunks::ChunkCount(n, chunk_cells);
      }
    }
    if (r.pos() != data.size()) r.Fail("end", "extra bytes after the cells");
    auto checker = std::make_shared<const CellChunks>(
        file, data.data(), chunk_cells, std::move(cells), hashes, data.data() + data_start,
        data.data() + data.size(), keeper);
    // Without a mapping the arrays are copies: check them now, against the bytes they came from.
    if (keeper) {
      chunks = std::move(checker);
    } else {
      checker->RequireAll();
    }
  } else if (r.pos() != checked) {
    r.Fail("end", "extra bytes before the checksum");
  }
  if (!expected_identity.empty() && identity != expected_identity) {
    throw InputError(file, 0, "robot_identity",
                     "built for robot hash " + identity + " but the robot is " +
                         std::string(expected_identity) + "; rebuild with `ctamp kinmap build`");
  }
  KinematicMaps maps(std::move(robot_name), std::move(identity), resolution, angle_step,
                     std::move(pairs), std::move(arms), build_time_s);
  maps.format_version_ = version;
  maps.chunks_ = std::move(chunks);
  return maps;
}

}  // namespace ctamp
