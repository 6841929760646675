#include "ctamp/symbolic/sequence.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "ctamp/common/error.h"
#include "ctamp/geometry/hybrid_pose.h"
#include "ctamp/scene/scene.h"

namespace ctamp {
namespace {

namespace fs = std::filesystem;

const fs::path kData = CTAMP_DATA_DIR;
const fs::path kBad = fs::path(CTAMP_TEST_DATA_DIR) / "bad" / "sequence";

const Scene& ShippedScene(const std::string& name) {
  static std::map<std::string, Scene> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    it = cache.emplace(name, LoadScene(kData / "scenes" / (name + ".yaml"))).first;
  }
  return it->second;
}

TEST(SequenceTest, EveryShippedSequenceParsesAgainstItsScene) {
  const std::map<std::string, std::string> scene_of = {
      {"pick_place", "pick_place"}, {"stacking", "stacking"},       {"fill_glass", "fill_glass"},
      {"regrasp_fig3", "regrasp"},  {"ur_bimanual", "ur_bimanual"}, {"panda_sort", "panda_sort"}};
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kData / "sequences")) {
    if (entry.path().extension() != ".txt") continue;
    const std::string stem = entry.path().stem().string();
    ASSERT_TRUE(scene_of.count(stem)) << "no scene known for " << entry.path();
    const Sequence seq = LoadSequence(entry.path(), ShippedScene(scene_of.at(stem)));
    EXPECT_EQ(seq.actions.size(), stem == "regrasp_fig3" || stem == "ur_bimanual" ? 4u : 6u)
        << stem;
    ++files;
  }
  EXPECT_EQ(files, 6);
}

TEST(SequenceTest, FillGlassHasTheSixActionsOfSectionVIIC2) {
  const Sequence seq =
      LoadSequence(kData / "sequences" / "fill_glass.txt", ShippedScene("fill_glass"));
  ASSERT_EQ(seq.actions.size(), 6u);
  const ActionKind kinds[] = {ActionKind::kPick, ActionKind::kPlace,       ActionKind::kMoveAway,
                              ActionKind::kPick, ActionKind::kPourPrepare, ActionKind::kPour};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(seq.actions[i].kind, kinds[i]) << i;
  EXPECT_EQ(seq.actions[0].arm, Arm::kLeft);
  EXPECT_EQ(seq.actions[3].arm, Arm::kRight);
  EXPECT_EQ(seq.actions[3].grasp, GraspType::kSide);
  EXPECT_EQ(seq.actions[4].target, "glass");
  EXPECT_EQ(seq.actions[4].object, "bottle");
  EXPECT_EQ(seq.actions[1].location, "table");
  EXPECT_EQ(seq.actions[2].object, "");
}

TEST(SequenceTest, RecordsLinesTextAndParametersInThePapersOrder) {
  const std::string text =
      "# a comment line\n"
      "\n"
      "  pick left_hand top Oz1 cup1   # trailing comment\n"
      "place left_hand top rack Oz1 cup1\n"
      "pick right_hand side Oz1 cup2\n"
      "stack right_hand side cup1 Oz1 cup2\n"
      "final cup2 -1.5\n";
  const Sequence seq = ParseSequence(text, "mem.txt", ShippedScene("pick_place"));
  ASSERT_EQ(seq.actions.size(), 4u);
  EXPECT_EQ(seq.file, fs::path("mem.txt"));
  EXPECT_EQ(seq.actions[0].line, 3);
  EXPECT_EQ(seq.actions[0].text, "pick left_hand top Oz1 cup1");
  EXPECT_EQ(seq.actions[1].kind, ActionKind::kPlace);
  EXPECT_EQ(seq.actions[1].location, "rack");
  EXPECT_EQ(seq.actions[1].orientation, Orientation::kOz1);
  EXPECT_EQ(seq.actions[3].kind, ActionKind::kStack);
  EXPECT_EQ(seq.actions[3].below, "cup1");
  EXPECT_EQ(seq.actions[3].object, "cup2");
  EXPECT_EQ(seq.actions[3].arm, Arm::kRight);
  ASSERT_EQ(seq.finals.size(), 1u);
  EXPECT_EQ(seq.finals[0].object, "cup2");
  EXPECT_EQ(seq.finals[0].angle, -1.5);
  EXPECT_EQ(seq.finals[0].line, 7);
}

TEST(SequenceTest, TracksRegraspHandOverAndFreesTheGivingHand) {
  const Scene& scene = ShippedScene("regrasp");
  const Sequence seq = ParseSequence(
      "pick left_hand top Oz1 cup1\n"
      "place_regrasp left_hand top Oy1 cup1\n"
      "pick_regrasp right_hand bottom Oy1 cup1\n"
      "place right_hand bottom tray Oz2 cup1\n"
      "pick left_hand bottom Oz2 cup1\n",  // the left hand is free again
      "mem.txt", scene);
  EXPECT_EQ(seq.actions.size(), 5u);
  // Without the hand-over the left hand still holds the cup.
  EXPECT_THROW(ParseSequence("pick left_hand top Oz1 cup1\n"
                             "place_regrasp left_hand top Oy1 cup1\n"
                             "pick left_hand top Oy1 cup1\n",
                             "mem.txt", scene),
               InputError);
}

TEST(SequenceTest, UnstackingFromTheTopIsAllowed) {
  const Sequence seq = ParseSequence(
      "pick left_hand top Oz1 cup2\nstack left_hand top cup1 Oz1 cup2\n"
      "pick left_hand top Oz1 cup2\nplace left_hand top table Oz1 cup2\n"
      "pick left_hand top Oz1 cup1\n",
      "mem.txt", ShippedScene("stacking"));
  EXPECT_EQ(seq.actions.size(), 5u);
}

TEST(SequenceTest, ActionKindsPrintAsWritten) {
  EXPECT_EQ(ToString(ActionKind::kPickRegrasp), "pick_regrasp");
  EXPECT_EQ(ToString(ActionKind::kPourPrepare), "pour_prepare");
  EXPECT_EQ(ToString(ActionKind::kMoveAway), "move_away");
}

TEST(SequenceTest, UnreadableFileIsAnInputError) {
  EXPECT_THROW(LoadSequence(kBad / "does_not_exist.txt", ShippedScene("pick_place")), InputError);
}

/// Each bad file states its scene and the expected error in its first two lines:
/// `# scene: NAME` and `# expect: LINE FIELD`.
TEST(SequenceTest, EveryBadFileNamesTheRightLineAndParameter) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kBad)) {
    if (entry.path().extension() != ".txt") continue;
    std::ifstream in(entry.path());
    std::string scene_line, expect_line;
    std::getline(in, scene_line);
    std::getline(in, expect_line);
    std::istringstream s(scene_line), e(expect_line);
    std::string hash, key, scene_name, field;
    int line = 0;
    s >> hash >> key >> scene_name;
    e >> hash >> key >> line >> field;
    ASSERT_EQ(key, "expect:") << entry.path();
    try {
      LoadSequence(entry.path(), ShippedScene(scene_name));
      ADD_FAILURE() << entry.path() << " parsed without error";
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), entry.path().string());
      EXPECT_EQ(error.line(), line) << entry.path() << ": " << error.what();
      EXPECT_EQ(error.field(), field) << entry.path() << ": " << error.what();
    }
    ++files;
  }
  EXPECT_GE(files, 25);
}

TEST(SequenceTest, MessagesSayWhatIsWrong) {
  const Scene& scene = ShippedScene("pick_place");
  try {
    ParseSequence("pick left_hand top Oz1 cup1\npick left_hand top Oz1 cup2\n", "m.txt", scene);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "m.txt:2: side: the left_hand already holds cup1");
  }
  try {
    ParseSequence("pick left_hand top Oz1 rack\n", "m.txt", scene);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(it is a location)"), std::string::npos) << e.what();
  }
  try {
    ParseSequence("pick left_hand top Oz1\n", "m.txt", scene);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("usage: pick SIDE GRASP ORIENTATION OBJECT"),
              std::string::npos)
        << e.what();
  }
}

TEST(SequenceTest, WrapsFinalAnglesIntoTheHalfOpenInterval) {
  const Scene& scene = ShippedScene("pick_place");
  const std::string pick_place = "pick left_hand top Oz1 cup1\nplace left_hand top rack Oz1 cup1\n";
  for (const double goal : {4.0, -7.5, 1000.25, -3 * std::numbers::pi}) {
    SCOPED_TRACE(goal);
    const Sequence seq =
        ParseSequence(pick_place + "final cup1 " + std::to_string(goal) + "\n", "final.txt", scene);
    ASSERT_EQ(seq.finals.size(), 1u);
    const double expected = WrapAngle(std::stod(std::to_string(goal)));
    EXPECT_EQ(seq.finals[0].angle, expected);
    EXPECT_GT(seq.finals[0].angle, -std::numbers::pi);
    EXPECT_LE(seq.finals[0].angle, std::numbers::pi);
  }
}

TEST(SequenceTest, RefusesAPlaceOnALocationTooSmallForTheObject) {
  Scene scene = ShippedScene("stacking");
  Location* area = nullptr;
  for (Location& l : scene.locations) area = l.name == "stack_area" ? &l : area;
  ASSERT_NE(area, nullptr);
  area->half_size.x() = 0.02;  // 4 cm deep; the cups are 8 cm wide
  try {
    ParseSequence("pick left_hand side Oz1 cup1\nplace left_hand side stack_area Oz1 cup1\n",
                  "small.txt", scene);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "location");
    const std::string what = e.what();
    EXPECT_NE(what.find("location 'stack_area' (0.04 x 0.4 m) is too small for cup1 in Oz1"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("footprint is 0.08 x 0.08 m"), std::string::npos) << what;
  }
  // Exactly as wide as the cup: it fits (one position along x).
  area->half_size.x() = scene.FindObject("cup1")->radius;
  EXPECT_NO_THROW(
      ParseSequence("pick left_hand side Oz1 cup1\nplace left_hand side stack_area Oz1 cup1\n",
                    "fits.txt", scene));
}

// A line of whitespace other than space, tab, CR and LF (the fuzzer found a form feed) is blank;
// it used to pass the emptiness check with no token and index an empty vector.
TEST(SequenceTest, ALineOfFormFeedsIsBlank) {
  const Scene& scene = ShippedScene("pick_place");
  const Sequence seq = ParseSequence("\f\n\v \f\npick left_hand top Oz1 cup1\n", "ff.txt", scene);
  ASSERT_EQ(seq.actions.size(), 1u);
  EXPECT_EQ(seq.actions[0].line, 3);
  const fs::path fuzz = fs::path(CTAMP_TEST_DATA_DIR) / "bad" / "fuzz" / "sequence";
  EXPECT_THROW(LoadSequence(fuzz / "form_feed_line.txt", scene), InputError);
}

}  // namespace
}  // namespace ctamp
