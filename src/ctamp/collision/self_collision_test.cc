#include "ctamp/collision/self_collision.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <fstream>
#include <set>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

namespace fs = std::filesystem;

const fs::path kRobots = fs::path(CTAMP_TEST_DATA_DIR) / "robots";

RobotModel MeshRobot() {
  return RobotModel::Load(kRobots / "mesh_torso" / "mesh_torso.urdf",
                          kRobots / "mesh_torso" / "mesh_torso.profile.yaml",
                          {.mesh_paths = {.package_paths = {kRobots}}});
}

std::set<std::pair<std::string, std::string>> Names(const std::vector<DisabledLinkPair>& pairs) {
  std::set<std::pair<std::string, std::string>> out;
  for (const auto& p : pairs) out.emplace(p.link1, p.link2);
  return out;
}

TEST(SelfCollisionTest, PairsOverlappingInEveryConfigurationAreAlwaysInCollision) {
  // Without the zero-configuration rule, the shapes that overlap rigidly (a shoulder sphere
  // inside its mounting flange) collide in every sample: "always". They are exactly the
  // pairs the zero-configuration rule leaves out, here.
  const RobotModel robot = RobotModel::LoadDefault();
  const SelfCollisionPairs pairs =
      SampleSelfCollisionPairs(robot, {.samples = 300}, {.ignore_pairs_colliding_at_zero = false});
  ASSERT_FALSE(pairs.always.empty());
  const Scene empty;
  const FclCollisionWorld world(robot, empty);
  std::set<std::pair<std::string, std::string>> at_zero;
  for (const auto& [a, b] : world.IgnoredRobotPairs()) {
    const auto link = [](const std::string& n) { return n.substr(0, n.find('#')); };
    at_zero.emplace(std::min(link(a), link(b)), std::max(link(a), link(b)));
  }
  for (const auto& p : Names(pairs.always))
    EXPECT_TRUE(at_zero.count(p)) << p.first << "/" << p.second;
  // Never and always are disjoint, and the far-apart shoulders never meet.
  for (const auto& p : Names(pairs.never)) EXPECT_FALSE(Names(pairs.always).count(p));
  EXPECT_TRUE(Names(pairs.never).count({"left_arm_link2", "right_arm_link2"}));
}

TEST(SelfCollisionTest, SamplingIsDeterministicAndMeetsSeparatedArms) {
  const RobotModel robot = RobotModel::LoadDefault();
  const SelfCollisionPairs a = SampleSelfCollisionPairs(robot, {.samples = 200, .seed = 7});
  const SelfCollisionPairs b = SampleSelfCollisionPairs(robot, {.samples = 200, .seed = 7});
  EXPECT_EQ(a.always, b.always);
  EXPECT_EQ(a.never, b.never);
  // Pairs that did collide in some sample are in neither list: the hands meet sometimes.
  const Scene empty;
  const FclCollisionWorld world(robot, empty);
  EXPECT_LT(a.never.size() + a.always.size(), world.CheckedRobotLinkPairs().size());
}

TEST(SelfCollisionTest, MeshRobotPairsAreCachedByIdentity) {
  const fs::path cache = fs::temp_directory_path() / "ctamp_self_collision_cache";
  fs::remove_all(cache);
  ::setenv("CTAMP_CACHE_DIR", cache.c_str(), 1);
  const RobotModel robot = MeshRobot();
  const SelfCollisionOptions options{.samples = 200};
  const SelfCollisionPairs first = LoadOrSampleSelfCollisionPairs(robot, options);
  const fs::path file = SelfCollisionCachePath(robot, options);
  ASSERT_TRUE(fs::exists(file));
  EXPECT_EQ(first.samples, 200);
  EXPECT_FALSE(first.never.empty());
  // The second call reads the file: a damaged file is sampled again and rewritten.
  const SelfCollisionPairs second = LoadOrSampleSelfCollisionPairs(robot, options);
  EXPECT_EQ(second.never, first.never);
  EXPECT_EQ(second.always, first.always);
  std::ofstream(file) << "{ not json";
  const SelfCollisionPairs third = LoadOrSampleSelfCollisionPairs(robot, options);
  EXPECT_EQ(third.never, first.never);
  // A robot of primitives needs no sampling.
  EXPECT_TRUE(LoadOrSampleSelfCollisionPairs(RobotModel::LoadDefault(), options).never.empty());
  ::unsetenv("CTAMP_CACHE_DIR");
  fs::remove_all(cache);
}

TEST(SelfCollisionTest, OptionsAreValidated) {
  EXPECT_THROW((SelfCollisionOptions{.samples = 10}.Validate()), InputError);
  EXPECT_THROW((SelfCollisionOptions{.always_fraction = 0}.Validate()), InputError);
}

}  // namespace
}  // namespace ctamp
