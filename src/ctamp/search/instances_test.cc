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

}  // namespace
}  // namespace ctamp
