#include "ctamp/experiments/filter_scaling.h"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>

#include "ctamp/common/error.h"
#include "ctamp/constraints/build_network.h"

namespace ctamp {
namespace {

// Kinematic bounds that allow every angle everywhere: the study measures the filter's time,
// not the maps'.
class AnyAngleBounds final : public KinematicBounds {
 public:
  LinearBounds Linearize(Arm, std::string_view, const Box3&) const override {
    return {.feasible = true,
            .n_lo = Eigen::Vector3d::Zero(),
            .m_lo = -std::numbers::pi,
            .n_hi = Eigen::Vector3d::Zero(),
            .m_hi = std::numbers::pi};
  }
};

TEST(FilterScalingTest, SceneHasSevenObjectsAndNetworksStartAt28Variables) {
  const Scene scene = FilterScalingScene();
  EXPECT_EQ(scene.objects.size(), 7u);
  const ConstraintNetwork pick = BuildNetwork(scene, FilterScalingSequence(scene, "pick-place", 1));
  // 28 fixed initial-pose variables plus the pick's TCP (x, y, z, gamma), §VIII-A.
  EXPECT_EQ(pick.variables.size(), 32u);
}

TEST(FilterScalingTest, SequencesAlternateAndStackingStacksOnThePreviousCup) {
  const Scene scene = FilterScalingScene();
  const Sequence pp = FilterScalingSequence(scene, "pick-place", 10);
  const Sequence st = FilterScalingSequence(scene, "stacking", 10);
  ASSERT_EQ(pp.actions.size(), 10u);
  ASSERT_EQ(st.actions.size(), 10u);
  EXPECT_EQ(pp.actions[9].kind, ActionKind::kPlace);
  EXPECT_EQ(st.actions[1].kind, ActionKind::kPlace);
  EXPECT_EQ(st.actions[9].kind, ActionKind::kStack);
  EXPECT_EQ(st.actions[9].below, "cup4");
  EXPECT_EQ(st.actions[9].object, "cup5");
  EXPECT_THROW(FilterScalingSequence(scene, "pick-place", 11), InputError);
  EXPECT_THROW(FilterScalingSequence(scene, "juggling", 2), InputError);
}

TEST(FilterScalingTest, RowsGrowWithActionsAndStackingMultipliesDomains) {
  const AnyAngleBounds bounds;
  FilterScalingOptions options;
  options.max_actions = 4;
  options.repeats = 1;
  const std::vector<FilterScalingRow> rows = RunFilterScaling(bounds, options);
  ASSERT_EQ(rows.size(), 8u);
  for (std::size_t i = 1; i < 4; ++i) {
    EXPECT_GT(rows[i].num_variables, rows[i - 1].num_variables);
    EXPECT_GT(rows[i].num_constraints, rows[i - 1].num_constraints);
  }
  EXPECT_EQ(rows[3].task, "pick-place");
  EXPECT_EQ(rows[3].num_domains, 1);
  EXPECT_EQ(rows[7].task, "stacking");
  EXPECT_EQ(rows[7].num_domains, 3);  // one stack with equal orientations, §VI-D
  for (const FilterScalingRow& r : rows) {
    EXPECT_GT(r.domains_kept, 0) << r.task << " " << r.num_actions;
    EXPECT_GT(r.filter_ms, 0);
  }
  const std::filesystem::path csv =
      std::filesystem::path(CTAMP_BINARY_DIR) / "filter_scaling_test.csv";
  WriteFilterScalingCsv(rows, csv);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("task,num_actions,num_variables,num_constraints,filter_ms", 0), 0u);
  int n = 0;
  while (std::getline(in, line)) ++n;
  EXPECT_EQ(n, 8);
}

TEST(FilterScalingTest, RejectsBadOptions) {
  const AnyAngleBounds bounds;
  FilterScalingOptions options;
  options.max_actions = 0;
  EXPECT_THROW(RunFilterScaling(bounds, options), InputError);
  options.max_actions = 3;
  options.repeats = 0;
  EXPECT_THROW(RunFilterScaling(bounds, options), InputError);
}

}  // namespace
}  // namespace ctamp
