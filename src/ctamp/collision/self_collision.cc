#include "ctamp/collision/self_collision.h"

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <system_error>

#include "ctamp/common/atomic_file.h"
#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"

namespace ctamp {
namespace {

using NamePair = std::pair<std::string, std::string>;

constexpr std::string_view kCacheFormat = "ctamp-self-collision";
constexpr int kCacheVersion = 1;

bool HasMeshes(const RobotModel& robot) {
  for (const RobotLink& l : robot.links()) {
    for (const CollisionShape& s : l.shapes) {
      if (s.type == CollisionShape::Type::kMesh) return true;
    }
  }
  return false;
}

nlohmann::json PairsJson(const std::vector<DisabledLinkPair>& pairs) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : pairs) out.push_back({p.link1, p.link2});
  return out;
}

std::vector<DisabledLinkPair> PairsFromJson(const nlohmann::json& j, const std::string& reason) {
  std::vector<DisabledLinkPair> out;
  for (const auto& p : j)
    out.push_back({p.at(0).get<std::string>(), p.at(1).get<std::string>(), reason});
  return out;
}

}  // namespace

void SelfCollisionOptions::Validate() const {
  if (samples < 100) throw InputError("SelfCollisionOptions", 0, "samples", "must be >= 100");
  if (!(always_fraction > 0 && always_fraction <= 1)) {
    throw InputError("SelfCollisionOptions", 0, "always_fraction", "must be in (0, 1]");
  }
}

SelfCollisionPairs SampleSelfCollisionPairs(const RobotModel& robot,
                                            const SelfCollisionOptions& options,
                                            const FclWorldOptions& world_options) {
  options.Validate();
  const Scene empty;
  const FclCollisionWorld world(robot, empty, world_options);
  std::map<NamePair, int> hits;
  for (const auto& p : world.CheckedRobotLinkPairs()) hits[p] = 0;
  std::mt19937 rng(static_cast<std::mt19937::result_type>(options.seed));
  WorldState state = InitialWorldState(empty);
  for (int k = 0; k < options.samples; ++k) {
    for (Arm a : kBothArms) state.q[Index(a)] = robot.arm(a).RandomWithinLimits(&rng);
    for (const auto& p : world.CollidingRobotLinkPairs(state)) ++hits[p];
  }
  SelfCollisionPairs out;
  out.samples = options.samples;
  const int always = static_cast<int>(std::ceil(options.always_fraction * options.samples));
  for (const auto& [p, n] : hits) {
    if (n >= always) out.always.push_back({p.first, p.second, "always"});
    if (n == 0) out.never.push_back({p.first, p.second, "never"});
  }
  return out;
}

std::filesystem::path SelfCollisionCachePath(const RobotModel& robot,
                                             const SelfCollisionOptions& options) {
  return CacheDir() / ("selfcollision-" + robot.name() + "-" + robot.identity() + "-s" +
                       std::to_string(options.samples) + ".json");
}

SelfCollisionPairs LoadOrSampleSelfCollisionPairs(const RobotModel& robot,
                                                  const SelfCollisionOptions& options) {
  if (!HasMeshes(robot) || robot.has_srdf()) return {};
  const std::filesystem::path path = SelfCollisionCachePath(robot, options);
  if (std::ifstream in(path); in) {
    try {
      const nlohmann::json j = nlohmann::json::parse(in);
      if (j.at("format") == kCacheFormat && j.at("version") == kCacheVersion &&
          j.at("identity") == robot.identity() && j.at("samples") == options.samples &&
          j.at("seed") == options.seed) {
        SelfCollisionPairs out;
        out.samples = options.samples;
        out.always = PairsFromJson(j.at("always"), "always");
        out.never = PairsFromJson(j.at("never"), "never");
        return out;
      }
    } catch (const nlohmann::json::exception&) {
      // A damaged cache file is sampled again and overwritten.
    }
  }
  SelfCollisionPairs out = SampleSelfCollisionPairs(robot, options);
  const nlohmann::json j = {{"format", kCacheFormat},          {"version", kCacheVersion},
                            {"robot", robot.name()},           {"identity", robot.identity()},
                            {"samples", out.samples},          {"seed", options.seed},
                            {"always", PairsJson(out.always)}, {"never", PairsJson(out.never)}};
  try {
    WriteFileAtomically(path, j.dump(1) + "\n");
  } catch (const InputError&) {
    // The cache is an optimisation: one that cannot be written is skipped.
  }
  return out;
}

RobotModel WithSelfCollisionPairs(RobotModel robot, const SelfCollisionOptions& options) {
  const SelfCollisionPairs pairs = LoadOrSampleSelfCollisionPairs(robot, options);
  if (pairs.always.empty()) return robot;
  return std::move(robot).WithDisabledPairs(pairs.always);
}

}  // namespace ctamp
