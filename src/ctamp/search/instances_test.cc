#include "ctamp/search/instances.h"

#include <gtest/gtest.h>

#include <set>

#include "ctamp/search/search.h"
#include "ctamp/search/test_scenes.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {
namespace {

TEST(InstanceShiftTest, SeedZeroIsNoShiftAndOtherSeedsAreDeterministicOffsetsInTheUnitCube) {
  for (int action = 0; action < 3; ++action) {
    for (double d : MakeInstanceShift(0, action)) EXPECT_EQ(d, 0.0);
  }
  std::set<double> seen;
  for (std::uint64_t seed : {1u, 2u, 1000u}) {
    for (int action = 0; action < 3; ++action) {
      const InstanceShift s = MakeInstanceShift(seed, action);
      EXPECT_EQ(s, MakeInstanceShift(seed, action));
      for (double d : s) {
        EXPECT_GE(d, 0.0);
        EXPECT_LT(d, 1.0);
        seen.insert(d);
      }
    }
  }
  EXPECT_EQ(seen.size(), 3u * 3u * 4u);  // every seed and action its own offsets
}

TEST(InstanceShiftTest, AShiftedPlaceSequenceStaysInTheRegionAndSpreadsOverIt) {
  const Scene scene = testing_scenes::TwoCupScene();
  const Sequence sequence = ParseSequence(
      "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\n", "t.txt", scene);
  SymbolicGeometricState state = InitialState(scene, {JointVector::Zero(), JointVector::Zero()});
  state.world.held[0] = 0;
  const SearchOptions options;
  const InstanceShift shift = MakeInstanceShift(7, 1);
  // The placement region of a cup of radius 0.04 on the 0.6 x 1.0 top: centre +- (0.26, 0.46).
  int quadrant[4] = {0, 0, 0, 0};
  for (int k = 0; k < 64; ++k) {
    const std::optional<Instance> plain =
        MakeInstance(scene, state, sequence.actions[1], k, options);
    const std::optional<Instance> shifted =
        MakeInstance(scene, state, sequence.actions[1], k, options, shift);
    ASSERT_TRUE(plain && shifted);
    const Eigen::Vector3d p = shifted->X_WO.translation();
    EXPECT_LE(std::abs(p.x() - 0.7), 0.26 + 1e-12);
    EXPECT_LE(std::abs(p.y()), 0.46 + 1e-12);
    EXPECT_NE(plain->sampled, shifted->sampled);
    ++quadrant[(p.x() > 0.7) * 2 + (p.y() > 0)];
  }
  for (int q : quadrant) {  // a shifted Halton set is still evenly spread (16 each, +- base 3)
    EXPECT_GE(q, 12);
    EXPECT_LE(q, 20);
  }
}

TEST(FinalAnglesTest, TheLastPlaceLikeActionOfAnObjectCarriesItsGoal) {
  const Scene scene = testing_scenes::TwoCupScene();
  const Sequence sequence = ParseSequence(
      "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\n"
      "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\n"
      "final cup1 1.5\nfinal cup2 0\n",
      "t.txt", scene);
  const FinalAngles finals = ResolveFinalAngles(scene, sequence);
  ASSERT_EQ(finals.at_action.size(), 4u);
  EXPECT_FALSE(finals.at_action[1]);  // cup1 moves again afterwards
  ASSERT_TRUE(finals.at_action[3]);
  EXPECT_EQ(*finals.at_action[3], 1.5);
  EXPECT_TRUE(finals.unmet.empty());  // cup2 never moves and already stands at 0
}

TEST(FinalAnglesTest, AGoalAnUnmovedObjectMissesIsUnmet) {
  const Scene scene = testing_scenes::TwoCupScene();
  const Sequence sequence = ParseSequence(
      "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\nfinal cup2 0.5\n", "t.txt",
      scene);
  const FinalAngles finals = ResolveFinalAngles(scene, sequence);
  ASSERT_EQ(finals.unmet.size(), 1u);
  EXPECT_NE(finals.unmet[0].find("cup2 (line 3)"), std::string::npos) << finals.unmet[0];
}

TEST(FinalAnglesTest, AGoalFixesThePlacementAngleAndAStackMissingItHasNoInstance) {
  const Scene scene = testing_scenes::TwoCupScene();
  const Sequence sequence = ParseSequence(
      "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\n"
      "pick left_hand top Oz1 cup2\nstack left_hand top cup1 Oz1 cup2\n",
      "t.txt", scene);
  SymbolicGeometricState state = InitialState(scene, {JointVector::Zero(), JointVector::Zero()});
  state.world.held[0] = 0;
  const SearchOptions options;
  for (int k = 0; k < 8; ++k) {
    const std::optional<Instance> placed =
        MakeInstance(scene, state, sequence.actions[1], k, options, {}, 1.0);
    ASSERT_TRUE(placed);
    EXPECT_EQ(placed->sampled.back(), 1.0);
    EXPECT_EQ(placed->object_angle, 1.0);
    EXPECT_TRUE(placed->X_WO.linear().isApprox(
        Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  }
  // cup2 goes onto cup1 with cup1's angle (0): a goal of 1.0 leaves no instance, 0 one.
  state.world.held[0] = 1;
  EXPECT_EQ(InstanceCount(scene, state, sequence.actions[3], options, 1.0), 1);
  EXPECT_FALSE(MakeInstance(scene, state, sequence.actions[3], 0, options, {}, 1.0));
  EXPECT_TRUE(MakeInstance(scene, state, sequence.actions[3], 0, options, {}, 0.0));
}

}  // namespace
}  // namespace ctamp
