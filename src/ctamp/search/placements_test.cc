#include "ctamp/search/placements.h"

#include <gtest/gtest.h>

#include <functional>
#include <utility>

#include "ctamp/search/test_scenes.h"

namespace ctamp {
namespace {

// Answers ObjectCollides by a rule on the object's pose and counts the calls; InCollision is
// never asked.
class FakeObjectCollision final : public CollisionChecker {
 public:
  using Rule = std::function<ObjectCollision(const WorldState&, int)>;
  explicit FakeObjectCollision(Rule rule) : rule_(std::move(rule)) {}
  bool InCollision(const WorldState&) const override {
    ADD_FAILURE() << "the placement test asks ObjectCollides only";
    return false;
  }
  ObjectCollision ObjectCollides(const WorldState& state, int object) const override {
    ++calls;
    return rule_(state, object);
  }
  mutable int calls = 0;

 private:
  Rule rule_;
};

// A board 2 cm above the table's cups: any object whose base is above z = 0.81 meets it.
ObjectCollision UnderABoard(const WorldState& state, int object) {
  const bool hit = state.X_WO[static_cast<std::size_t>(object)].translation().z() > 0.81;
  return {.known = true, .collides = hit, .other = -1};
}

SearchOptions Options() { return SearchOptions{.pick_samples = 3, .place_samples = 5}; }

constexpr const char* kStackOntoAStandingCup =
    "pick left_hand top Oz1 cup2\n"
    "stack left_hand top cup1 Oz1 cup2\n";

TEST(PlacementsTest, AStackOntoAnObjectThatNeverMovedIsBlockedByAFixedBodyAboveIt) {
  const Scene scene = testing_scenes::TwoCupScene();
  const Sequence sequence = ParseSequence(kStackOntoAStandingCup, "s.txt", scene);
  const FakeObjectCollision board(UnderABoard);
  EXPECT_FALSE(BlockedPlacement(scene, sequence, 0, Options(), board));  // a pick
  EXPECT_TRUE(BlockedPlacement(scene, sequence, 1, Options(), board));
  EXPECT_EQ(FirstBlockedPlacement(scene, sequence, Options(), board), 2);
  // Without the board nothing is blocked.
  const FakeObjectCollision free([](const WorldState&, int) {
    return ObjectCollision{.known = true, .collides = false, .other = -1};
  });
  EXPECT_EQ(FirstBlockedPlacement(scene, sequence, Options(), free), 0);
  // A checker that cannot tell blocks nothing.
  const FakeObjectCollision unknown([](const WorldState&, int) {
    return ObjectCollision{.known = false, .collides = true, .other = -1};
  });
  EXPECT_EQ(FirstBlockedPlacement(scene, sequence, Options(), unknown), 0);
}

TEST(PlacementsTest, AStackOntoAnObjectMovedBeforeIsLeftToTheSearch) {
  const Scene scene = testing_scenes::TwoCupScene();
  const Sequence sequence = ParseSequence(
      "pick left_hand top Oz1 cup1\n"
      "place left_hand top table Oz1 cup1\n"
      "pick left_hand top Oz1 cup2\n"
      "stack left_hand top cup1 Oz1 cup2\n",
      "s.txt", scene);
  const FakeObjectCollision board(UnderABoard);
  // Where cup1 stands is a choice: its own place (at z = 0.8) is free, the stack not judged.
  EXPECT_EQ(FirstBlockedPlacement(scene, sequence, Options(), board), 0);
}

TEST(PlacementsTest, APlaceIsBlockedOnlyWhenEveryInstanceIsAndTheTestStopsAtTheFirstFreeOne) {
  const Scene scene = testing_scenes::TwoCupScene();
  const Sequence sequence = ParseSequence(
      "pick left_hand top Oz1 cup1\n"
      "place left_hand top table Oz1 cup1\n",
      "s.txt", scene);
  // Every spot of the table is taken: blocked, after testing all 5 instances.
  const FakeObjectCollision everywhere([](const WorldState&, int) {
    return ObjectCollision{.known = true, .collides = true, .other = -1};
  });
  EXPECT_TRUE(BlockedPlacement(scene, sequence, 1, Options(), everywhere));
  EXPECT_EQ(everywhere.calls, 5);
  // Only the side y > 0.01 is taken and the first instance (the table's centre, y = 0) is free:
  // one test.
  const FakeObjectCollision one_side([](const WorldState& state, int object) {
    const bool hit = state.X_WO[static_cast<std::size_t>(object)].translation().y() > 0.01;
    return ObjectCollision{.known = true, .collides = hit, .other = -1};
  });
  EXPECT_FALSE(BlockedPlacement(scene, sequence, 1, Options(), one_side));
  EXPECT_EQ(one_side.calls, 1);
}

TEST(PlacementsTest, AnObjectInTheWayBlocksOnlyWhileItStandsWhereItStarted) {
  const Scene scene = testing_scenes::TwoCupScene();
  // cup1 (index 0) is in the way of every placement of cup2.
  const FakeObjectCollision cup1_in_the_way([](const WorldState&, int object) {
    return ObjectCollision{.known = true, .collides = object == 1, .other = 0};
  });
  const Sequence standing = ParseSequence(
      "pick left_hand top Oz1 cup2\n"
      "place left_hand top table Oz1 cup2\n",
      "s.txt", scene);
  EXPECT_EQ(FirstBlockedPlacement(scene, standing, Options(), cup1_in_the_way), 2);
  // Once cup1 has moved, where it is is a choice of the search: not blocked.
  const Sequence moved = ParseSequence(
      "pick left_hand top Oz1 cup1\n"
      "place left_hand top table Oz1 cup1\n"
      "pick right_hand top Oz1 cup2\n"
      "place right_hand top table Oz1 cup2\n",
      "s.txt", scene);
  EXPECT_EQ(FirstBlockedPlacement(scene, moved, Options(), cup1_in_the_way), 0);
}

}  // namespace
}  // namespace ctamp
