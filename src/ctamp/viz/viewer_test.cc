#include "ctamp/viz/viewer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "ctamp/common/error.h"
#include "ctamp/viz/test_solution.h"
#include "ctamp/viz/viewer_bundle.h"

namespace ctamp {
namespace {

using nlohmann::json;
using testing::TestSolution;

const json* FindShape(const json& data, const std::string& name) {
  for (const json& s : data["shapes"]) {
    if (s["name"] == name) return &s;
  }
  return nullptr;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

TEST(ViewerTest, DataHasEveryShapeAndTracksOnlyTheMovingOnes) {
  const TestSolution t;
  const json solution = t.Json();
  ViewerSummary summary;
  const json data = ViewerData(
      {.robot = &t.robot, .scene = &t.scene, .solution = &solution, .sequence = &t.sequence}, {},
      &summary);
  EXPECT_EQ(data["format"], "ctamp-viewer");
  EXPECT_EQ(data["outcome"], "solved");
  EXPECT_GT(summary.robot_shapes, 5);
  EXPECT_EQ(summary.shapes, static_cast<int>(data["shapes"].size()));
  EXPECT_EQ(summary.frames, static_cast<int>(data["frames"].size()));
  // The table and the robot's torso stand still; cup1 and the left hand move, cup2 does not.
  const json* table = FindShape(data, "table");
  const json* cup1 = FindShape(data, "cup1");
  const json* cup2 = FindShape(data, "cup2");
  const json* hand = FindShape(data, "left_hand");
  ASSERT_TRUE(table && cup1 && cup2 && hand);
  EXPECT_EQ((*table)["owner"], "fixed");
  EXPECT_EQ((*table)["type"], "box");
  EXPECT_TRUE(table->contains("pose"));
  EXPECT_EQ((*cup1)["owner"], "object");
  EXPECT_EQ((*cup1)["type"], "cylinder");
  EXPECT_NEAR((*cup1)["size"][0].get<double>(), 0.04, 1e-9);
  EXPECT_TRUE(cup1->contains("track"));
  EXPECT_TRUE(hand->contains("track"));
  EXPECT_TRUE(cup2->contains("pose"));
  EXPECT_FALSE(cup1->contains("culprit"));
  const int tracks = summary.moving_shapes;
  EXPECT_LT(tracks, summary.shapes);
  for (const json& f : data["frames"]) {
    ASSERT_EQ(f["poses"].size(), 7u * tracks);
  }
  // cup1's track: where the scene puts it in the first frame, elsewhere in the last.
  const int k = (*cup1)["track"];
  const json& first = data["frames"].front()["poses"];
  const json& last = data["frames"].back()["poses"];
  const Eigen::Vector3d p0 = t.scene.objects[0].X_WO.translation();
  EXPECT_NEAR(first[7 * k].get<double>(), p0.x(), 1e-4);
  EXPECT_NEAR(first[7 * k + 1].get<double>(), p0.y(), 1e-4);
  EXPECT_GT(std::abs(last[7 * k].get<double>() - p0.x()) +
                std::abs(last[7 * k + 1].get<double>() - p0.y()),
            1e-2);
  // Unit quaternions with w >= 0.
  const double w = first[7 * k + 3], x = first[7 * k + 4], y = first[7 * k + 5],
               z = first[7 * k + 6];
  EXPECT_NEAR(w * w + x * x + y * y + z * z, 1.0, 1e-4);
  EXPECT_GE(w, 0);
  EXPECT_EQ(data["lines"].size(), 2u);
  EXPECT_EQ(data["steps"][1]["text"], t.sequence.actions[1].text);
  EXPECT_TRUE(data["culprit"].is_null());
}

TEST(ViewerTest, RejectedSolutionShowsTheCulpritAndItsObjectInRed) {
  const TestSolution t;
  const json solution = t.RejectedJson(2);
  const json data = ViewerData(
      {.robot = &t.robot, .scene = &t.scene, .solution = &solution, .sequence = &t.sequence});
  EXPECT_EQ(data["outcome"], "rejected");
  EXPECT_EQ(data["frames"].size(), 1u);
  ASSERT_TRUE(data["culprit"].is_object());
  EXPECT_EQ(data["culprit"]["action"], 2);
  EXPECT_EQ(data["culprit"]["text"], t.sequence.actions[1].text);
  EXPECT_EQ(data["culprit"]["object"], "cup1");
  EXPECT_NE(data["culprit"]["explanation"].get<std::string>().find("cup1"), std::string::npos);
  EXPECT_EQ((*FindShape(data, "cup1"))["culprit"], true);
  EXPECT_FALSE(FindShape(data, "cup2")->contains("culprit"));
  // As the CLI does: the reason (the search's message) and the culprit's target location, which
  // is outlined in red.
  EXPECT_EQ(data["culprit"]["reason"], "initial filtering: no consistent domain");
  EXPECT_EQ(data["culprit"]["target_location"], "rack");
  EXPECT_NE(data["culprit"]["explanation"].get<std::string>().find("target location rack"),
            std::string::npos);
  int targets = 0;
  for (const json& l : data["locations"]) {
    if (l.value("culprit_target", false)) {
      ++targets;
      EXPECT_EQ(l["name"], "rack");
    }
  }
  EXPECT_EQ(targets, 1);
  // A culprit beyond the sequence is bad input.
  const json beyond = t.RejectedJson(5);
  EXPECT_THROW(
      (void)ViewerData(
          {.robot = &t.robot, .scene = &t.scene, .solution = &beyond, .sequence = &t.sequence}),
      InputError);
}

TEST(ViewerTest, DataHasEveryLocationAsARectangleOnItsSurface) {
  const TestSolution t;
  const json solution = t.Json();
  const json data = ViewerData({.robot = &t.robot, .scene = &t.scene, .solution = &solution});
  ASSERT_EQ(data["locations"].size(), t.scene.locations.size());
  for (std::size_t i = 0; i < t.scene.locations.size(); ++i) {
    const Location& l = t.scene.locations[i];
    const json& d = data["locations"][i];
    EXPECT_EQ(d["name"], l.name);
    EXPECT_EQ(d["body"], l.body);
    EXPECT_NEAR(d["size"][0].get<double>(), 2 * l.half_size.x(), 1e-5);
    EXPECT_NEAR(d["size"][1].get<double>(), 2 * l.half_size.y(), 1e-5);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(d["pose"][c].get<double>(), l.X_WL.translation()[c], 1e-5) << l.name;
    }
    EXPECT_FALSE(d.contains("culprit_target"));
  }
  // The shipped pick_place scene has the rack and the tray besides the table.
  const auto has = [&](const std::string& name) {
    for (const json& d : data["locations"]) {
      if (d["name"] == name) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("rack") && has("tray"));
}

TEST(ViewerTest, OutcomeTextCountsActionsInTheSingular) {
  const TestSolution t;
  json solution = t.Json();
  EXPECT_NE(
      ViewerData({.robot = &t.robot, .scene = &t.scene, .solution = &solution})["outcome_text"]
          .get<std::string>()
          .find("solved: 2 actions,"),
      std::string::npos);
  solution["steps"].erase(1);
  const std::string one =
      ViewerData({.robot = &t.robot, .scene = &t.scene, .solution = &solution})["outcome_text"];
  EXPECT_NE(one.find("solved: 1 action,"), std::string::npos) << one;
}

TEST(ViewerTest, StepsMustBelongToTheGivenSequence) {
  const TestSolution t;
  json solution = t.Json();
  solution["steps"][0]["text"] = "pick left_hand top Oz1 cup2";
  EXPECT_THROW(
      (void)ViewerData(
          {.robot = &t.robot, .scene = &t.scene, .solution = &solution, .sequence = &t.sequence}),
      InputError);
  // Without a sequence the steps are listed as they are.
  const json data = ViewerData({.robot = &t.robot, .scene = &t.scene, .solution = &solution});
  EXPECT_EQ(data["lines"][0]["text"], "pick left_hand top Oz1 cup2");
}

TEST(ViewerTest, HtmlIsSelfContainedAndNothingInTheDataEndsTheScript) {
  const TestSolution t;
  const json solution = t.Json();
  ViewerOptions options;
  options.title = "</script><b>x</b> & more";
  const std::string html = ViewerHtml(
      ViewerData({.robot = &t.robot, .scene = &t.scene, .solution = &solution}, options));
  EXPECT_GT(ViewerBundle().size(), 100000u);
  EXPECT_NE(html.find(ViewerBundle()), std::string::npos);
  EXPECT_EQ(Count(html, "</script>"), 2);
  EXPECT_EQ(Count(html, "<script"), 2);
  EXPECT_NE(html.find("<title>&lt;/script&gt;&lt;b&gt;x&lt;/b&gt; &amp; more - ctamp</title>"),
            std::string::npos);
  // Nothing is fetched: no src= or href= attributes and no import of a URL.
  EXPECT_EQ(Count(html, " src=\""), 0);
  EXPECT_EQ(Count(html, " href=\""), 0);
  EXPECT_NE(html.find("id=\"status\""), std::string::npos);
  // The data round-trips through the page.
  const auto begin = html.find("id=\"ctamp-data\">") + 16;
  const auto end = html.find("</script>", begin);
  const json back = json::parse(html.substr(begin, end - begin));
  EXPECT_EQ(back["title"], options.title);
}

TEST(ViewerTest, WriteViewerWritesTheFileAndReportsItsSize) {
  const TestSolution t;
  const json solution = t.Json();
  const std::filesystem::path out =
      std::filesystem::path(::testing::TempDir()) / "viewer_test_plan.html";
  const ViewerSummary s =
      WriteViewer(out, {.robot = &t.robot, .scene = &t.scene, .solution = &solution});
  EXPECT_EQ(std::filesystem::file_size(out), s.html_bytes);
  EXPECT_NE(s.BriefReport().find("frames"), std::string::npos);
  EXPECT_THROW((void)WriteViewer("/dev/null/plan.html",
                                 {.robot = &t.robot, .scene = &t.scene, .solution = &solution}),
               InputError);
  std::filesystem::remove(out);
}

TEST(ViewerTest, OptionsOutOfRangeAreBadInput) {
  EXPECT_THROW(ViewerOptions{.decimals = 2}.Validate(), InputError);
  EXPECT_THROW(ViewerOptions{.replay = {.joint_speed = -1}}.Validate(), InputError);
  EXPECT_NO_THROW(ViewerOptions{}.Validate());
}

/// Reaches everything at any angle, except TCP positions beyond x = 0.9.
class ShortArmBounds final : public KinematicBounds {
 public:
  LinearBounds Linearize(Arm, std::string_view, const Box3& box) const override {
    if (box.lo.x() > 0.9) return {};
    return {.feasible = true, .m_lo = -2 * std::numbers::pi, .m_hi = 2 * std::numbers::pi};
  }
};

TEST(ViewerTest, FilteredTcpBoxesHoldTheGraspAndComeFromTheConsistentPrefix) {
  TestSolution t;
  const ShortArmBounds bounds;
  const std::vector<TcpBox> boxes = FilteredTcpBoxes(t.scene, t.sequence, bounds);
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[0].action, 1);
  EXPECT_EQ(boxes[1].action, 2);
  // The top grasp of cup1 lies above its centre within epsilon: the pick box holds it and is
  // small; the place box lies over the rack.
  const Eigen::Vector3d p_cup = t.scene.objects[0].X_WO.translation();
  EXPECT_TRUE(boxes[0].box.Contains(p_cup + Eigen::Vector3d(0, 0, 0.08), 1e-6));
  EXPECT_LT(boxes[0].box.Size().maxCoeff(), 0.05);
  const Location& rack = *t.scene.FindLocation("rack");
  EXPECT_NEAR(0.5 * (boxes[1].box.lo.y() + boxes[1].box.hi.y()), rack.X_WL.translation().y(), 0.05);
  // cup1 out of reach: the whole sequence is inconsistent; with culprit 2 the boxes are those
  // of action 1 alone... which is itself unreachable here, so there are none.
  t.scene.objects[0].X_WO.translation().x() = 1.2;
  EXPECT_TRUE(FilteredTcpBoxes(t.scene, t.sequence, bounds, 1).empty());
  // The rack out of reach only: the prefix of action 1 is consistent and gives one box.
  t.scene.objects[0].X_WO.translation().x() = 0.58;
  Scene far = t.scene;
  for (Location& l : far.locations) {
    if (l.name == "rack") l.X_WL.translation().x() = 1.3;
  }
  const std::vector<TcpBox> prefix = FilteredTcpBoxes(far, t.sequence, bounds, 2);
  ASSERT_EQ(prefix.size(), 1u);
  EXPECT_EQ(prefix[0].action, 1);
}

}  // namespace
}  // namespace ctamp
