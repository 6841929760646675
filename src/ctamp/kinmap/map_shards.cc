#include "ctamp/kinmap/map_shards.h"

#include <fmt/format.h>

#include <cstring>

#include "ctamp/common/atomic_file.h"
#include "ctamp/common/error.h"
#include "ctamp/kinmap/binary_io.h"
#include "ctamp/kinmap/robot_maps.h"

namespace ctamp {
namespace {

using binary_io::Hex;
using binary_io::Reader;
using binary_io::Writer;
using binary_io::Xxh3;

constexpr char kMagic[8] = {'C', 'T', 'K', 'M', 'S', 'H', 'R', 'D'};
constexpr std::size_t kFixedHeaderBytes = 8 + 4 + 8;  // magic, version, file size
constexpr std::size_t kChecksumBytes = 8;
// Sanity limits on counts, as in the map file.
constexpr std::uint32_t kMaxPairs = 1024;
constexpr int kMaxCellsPerAxis = 4096;
constexpr std::int64_t kMaxCellsPerGrid = std::int64_t{1} << 26;
constexpr std::uint32_t kMaxShards = 1000000;

std::array<ArmSetup, 2> ArmsOf(const RobotModel& robot) {
  return {MakeArmSetup(robot, Arm::kLeft), MakeArmSetup(robot, Arm::kRight)};
}

}  // namespace

void SaveMapShard(const KinematicMapShard& s, const std::filesystem::path& path) {
  CTAMP_DEMAND(s.units.size() == s.reachable.size() && s.units.size() == s.arcs.size());
  Writer w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.Put(kMapShardFormatVersion);
  w.Put(std::uint64_t{0});  // the file size, filled in below
  w.PutString(s.robot_name);
  w.PutString(s.robot_identity);
  w.PutString(s.commit);
  w.Put(s.resolution);
  w.Put(s.angle_step);
  w.Put(static_cast<std::uint32_t>(s.shard.index));
  w.Put(static_cast<std::uint32_t>(s.shard.count));
  w.Put(static_cast<std::uint32_t>(s.pairs.size()));
  for (const std::string& name : s.pairs) w.PutString(name);
  for (const MapGrid& g : s.grids) {
    for (int d = 0; d < 3; ++d) w.Put(static_cast<std::int32_t>(g.origin[d]));
    for (int d = 0; d < 3; ++d) w.Put(static_cast<std::int32_t>(g.size[d]));
  }
  w.Put(static_cast<std::uint32_t>(s.units.size()));
  for (std::size_t u = 0; u < s.units.size(); ++u) {
    CTAMP_DEMAND(static_cast<int>(s.reachable[u].size()) == s.grids[s.units[u].arm].CellCount());
    w.Put(static_cast<std::uint32_t>(s.units[u].arm));
    w.Put(static_cast<std::uint32_t>(s.units[u].pair));
    w.PutArray(s.reachable[u]);
    for (const Arc& a : s.arcs[u]) w.Put(a.lo);
    for (const Arc& a : s.arcs[u]) w.Put(a.hi);
  }
  w.Put(s.cell_tests);
  w.Put(s.angle_tests);
  w.Put(s.ik_calls);
  w.Put(static_cast<std::uint32_t>(s.threads));
  w.Put(s.build_time_s);
  std::string& bytes = w.bytes();
  const std::uint64_t total = bytes.size() + kChecksumBytes;
  std::memcpy(bytes.data() + 12, &total, sizeof(total));
  w.Put(Xxh3(bytes.data(), bytes.size()));
  WriteFileAtomically(path, bytes);
}

KinematicMapShard LoadMapShard(const std::filesystem::path& path) {
  const std::string file = path.string();
  RequireInputFile(path, "kinematic map shard");
  const binary_io::MappedFile mapped(path, "kinematic map shard");
  const std::string_view data = mapped.bytes();
  if (data.size() < sizeof(kMagic) || std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0) {
    throw InputError(file, 0, "magic", "not a ctamp kinematic map shard file (bad magic)");
  }
  if (data.size() < kFixedHeaderBytes + kChecksumBytes) {
    throw InputError(file, 0, "header", "truncated at byte " + std::to_string(data.size()));
  }
  std::uint32_t version;
  std::memcpy(&version, data.data() + 8, sizeof(version));
  if (version != kMapShardFormatVersion) {
    throw InputError(file, 0, "version",
                     fmt::format("shard format version {} not supported (this ctamp reads {}); "
                                 "build the shard again",
                                 version, kMapShardFormatVersion));
  }
  std::uint64_t declared;
  std::memcpy(&declared, data.data() + 12, sizeof(declared));
  if (data.size() != declared) {
    throw InputError(
        file, 0, "size",
        data.size() < declared
            ? fmt::format("truncated at byte {} (the header declares {} bytes)", data.size(),
                          declared)
            : fmt::format("file has {} bytes but the header declares {}", data.size(), declared));
  }
  const std::size_t body = data.size() - kChecksumBytes;
  std::uint64_t stored;
  std::memcpy(&stored, data.data() + body, sizeof(stored));
  const std::uint64_t computed = Xxh3(data.data(), body);
  if (stored != computed) {
    throw InputError(file, 0, "checksum",
                     "checksum mismatch (stored " + Hex(stored) + ", computed " + Hex(computed) +
                         "): the file is corrupted");
  }
  Reader r(file, data.substr(0, body));
  r.GetArray<char>(kFixedHeaderBytes, "header");
  KinematicMapShard s;
  s.robot_name = r.GetString("robot_name");
  s.robot_identity = r.GetString("robot_identity");
  s.commit = r.GetString("commit");
  s.resolution = r.GetFinite("resolution");
  s.angle_step = r.GetFinite("angle_step");
  const auto index = r.Get<std::uint32_t>("shard.index");
  const auto count = r.Get<std::uint32_t>("shard.count");
  if (count < 1 || count > kMaxShards || index >= count) r.Fail("shard", "out of range");
  s.shard = {static_cast<int>(index), static_cast<int>(count)};
  const auto pairs = r.Get<std::uint32_t>("pair_count");
  if (pairs == 0 || pairs > kMaxPairs) r.Fail("pair_count", "out of range");
  for (std::uint32_t p = 0; p < pairs; ++p) s.pairs.push_back(r.GetString("pair.name"));
  for (MapGrid& g : s.grids) {
    g.resolution = s.resolution;
    for (int d = 0; d < 3; ++d) g.origin[d] = r.Get<std::int32_t>("grid.origin");
    for (int d = 0; d < 3; ++d) {
      g.size[d] = r.Get<std::int32_t>("grid.size");
      if (g.size[d] < 1 || g.size[d] > kMaxCellsPerAxis) r.Fail("grid.size", "out of range");
    }
    if (std::int64_t{g.size[0]} * g.size[1] * g.size[2] > kMaxCellsPerGrid) {
      r.Fail("grid.size", "too many cells");
    }
  }
  const auto units = r.Get<std::uint32_t>("unit_count");
  if (units > 2 * pairs) r.Fail("unit_count", "out of range");
  for (std::uint32_t u = 0; u < units; ++u) {
    const auto arm = r.Get<std::uint32_t>("unit.arm");
    const auto pair = r.Get<std::uint32_t>("unit.pair");
    if (arm > 1 || pair >= pairs) r.Fail("unit", "arm or pair out of range");
    s.units.push_back({static_cast<int>(arm), static_cast<int>(pair)});
    const auto n = static_cast<std::size_t>(s.grids[arm].CellCount());
    s.reachable.push_back(r.GetArray<std::uint8_t>(n, "reachable"));
    const std::vector<double> lo = r.GetArray<double>(n, "arc.lo");
    const std::vector<double> hi = r.GetArray<double>(n, "arc.hi");
    std::vector<Arc>& arcs = s.arcs.emplace_back(n);
    for (std::size_t c = 0; c < n; ++c) {
      if (s.reachable.back()[c] > 1 || !(lo[c] <= hi[c]) || !std::isfinite(lo[c]) ||
          !std::isfinite(hi[c])) {
        r.Fail("cells", "a reachable flag is neither 0 nor 1, or an arc is invalid");
      }
      arcs[c] = {lo[c], hi[c]};
    }
  }
  s.cell_tests = r.Get<std::int64_t>("cell_tests");
  s.angle_tests = r.Get<std::int64_t>("angle_tests");
  s.ik_calls = r.Get<std::int64_t>("ik_calls");
  s.threads = static_cast<int>(r.Get<std::uint32_t>("threads"));
  s.build_time_s = r.GetFinite("build_time_s");
  if (r.pos() != body) r.Fail("end", "extra bytes before the checksum");
  return s;
}

KinematicMapShard BuildKinematicMapShard(const RobotModel& robot, const KinmapOptions& options,
                                         const Shard& shard) {
  return BuildKinematicMapShard(ArmsOf(robot), robot.name(), robot.identity(), options, shard);
}

KinematicMaps MergeMapShardFiles(const RobotModel& robot,
                                 const std::vector<std::filesystem::path>& files,
                                 KinmapSummary* summary) {
  std::vector<KinematicMapShard> shards;
  std::vector<std::string> names;
  for (const std::filesystem::path& f : files) {
    shards.push_back(LoadMapShard(f));
    names.push_back(f.string());
  }
  return MergeKinematicMapShards(ArmsOf(robot), robot.identity(), shards, names, summary);
}

}  // namespace ctamp
