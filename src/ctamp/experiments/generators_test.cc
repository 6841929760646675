#include "ctamp/experiments/generators.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ctamp/reasoner/reasoner.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {
namespace {

Scene Base(ExperimentKind kind) {
  return LoadScene(std::filesystem::path(CTAMP_DATA_DIR) / "scenes" /
                   (std::string(TaskName(kind)) + ".yaml"));
}

double ShoulderDistance(const MovableObject& o, const std::array<double, 2>& shoulder) {
  return std::hypot(o.X_WO.translation().x() - shoulder[0], o.X_WO.translation().y() - shoulder[1]);
}

// The solve of every run refuses an initial state in collision (RequireCollisionFreeInitialState):
// the generated scenes of the seeds the experiments use (docs/RESULTS.md: 1000 + run) must pass.
TEST(GeneratorsTest, EveryGeneratedInitialStateIsCollisionFree) {
  const RobotModel robot = RobotModel::LoadDefault();
  for (ExperimentKind k : kAllExperiments) {
    const Scene base = Base(k);
    for (std::uint64_t seed = 1000; seed < 1100; ++seed) {
      const ExperimentInstance inst = GenerateInstance(k, base, seed);
      EXPECT_NO_THROW(RequireCollisionFreeInitialState(robot, inst.scene))
          << ToString(k) << " seed " << seed;
    }
  }
}

TEST(GeneratorsTest, NamesRoundTrip) {
  for (ExperimentKind k : kAllExperiments) EXPECT_EQ(ParseExperimentKind(ToString(k)), k);
  EXPECT_FALSE(ParseExperimentKind("all").has_value());
  EXPECT_FALSE(ParseExperimentKind("stack").has_value());
  EXPECT_TRUE(IsRejection(ExperimentKind::kRejectStacking));
  EXPECT_FALSE(IsRejection(ExperimentKind::kFillGlass));
}

TEST(GeneratorsTest, SameSeedGivesSameInstanceAndOtherSeedsDiffer) {
  for (ExperimentKind k : kAllExperiments) {
    const Scene base = Base(k);
    const ExperimentInstance a = GenerateInstance(k, base, 7);
    const ExperimentInstance b = GenerateInstance(k, base, 7);
    const ExperimentInstance c = GenerateInstance(k, base, 8);
    ASSERT_EQ(a.scene.objects.size(), base.objects.size());
    bool differs = false;
    for (std::size_t i = 0; i < a.scene.objects.size(); ++i) {
      EXPECT_TRUE(a.scene.objects[i].X_WO.isApprox(b.scene.objects[i].X_WO, 0.0))
          << ToString(k) << " " << a.scene.objects[i].name;
      differs |= !a.scene.objects[i].X_WO.isApprox(c.scene.objects[i].X_WO, 1e-9);
    }
    EXPECT_TRUE(differs) << ToString(k);
    EXPECT_EQ(a.unreachable_object, b.unreachable_object);
  }
}

TEST(GeneratorsTest, FeasibleInstancesKeepObjectsOnTheTableApartAndUpright) {
  for (ExperimentKind k :
       {ExperimentKind::kPickPlace, ExperimentKind::kStacking, ExperimentKind::kFillGlass}) {
    const Scene base = Base(k);
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
      const ExperimentInstance inst = GenerateInstance(k, base, seed);
      EXPECT_TRUE(inst.unreachable_object.empty());
      const auto& objects = inst.scene.objects;
      for (std::size_t i = 0; i < objects.size(); ++i) {
        const Eigen::Vector3d p = objects[i].X_WO.translation();
        EXPECT_NEAR(p.z(), base.objects[i].X_WO.translation().z(), 1e-12);
        EXPECT_GT(objects[i].X_WO.rotation()(2, 2), 1 - 1e-9);  // still upright
        EXPECT_GE(p.x(), 0.45);
        EXPECT_LE(p.x(), 1.15);
        for (std::size_t j = 0; j < i; ++j) {
          const double d = (p - objects[j].X_WO.translation()).head<2>().norm();
          EXPECT_GT(d, objects[i].radius + objects[j].radius + 0.05);
        }
        // Clear of the rack and tray.
        for (const FixedBody& b : inst.scene.bodies) {
          if (b.name == "table") continue;
          const Eigen::Vector3d c = b.X_WB.translation();
          EXPECT_TRUE(std::abs(p.x() - c.x()) >= 0.5 * b.size.x() + objects[i].radius ||
                      std::abs(p.y() - c.y()) >= 0.5 * b.size.y() + objects[i].radius)
              << ToString(k) << " seed " << seed << " " << objects[i].name << " on " << b.name;
        }
      }
      // The shipped sequence still parses against the instance.
      EXPECT_NO_THROW(LoadSequence(
          std::filesystem::path(CTAMP_DATA_DIR) / "sequences" / (std::string(TaskName(k)) + ".txt"),
          inst.scene));
    }
  }
}

TEST(GeneratorsTest, RejectionInstancesPutOneObjectOutOfReach) {
  int per_cup[3] = {0, 0, 0};
  for (ExperimentKind k : {ExperimentKind::kRejectPickPlace, ExperimentKind::kRejectStacking}) {
    const Scene base = Base(k);
    for (std::uint64_t seed = 0; seed < 60; ++seed) {
      const ExperimentInstance inst = GenerateInstance(k, base, seed);
      const MovableObject* cup = inst.scene.FindObject(inst.unreachable_object);
      ASSERT_NE(cup, nullptr) << inst.unreachable_object;
      // Out of reach of the task's grasp: top grasps for pick-place, side grasps for stacking.
      EXPECT_GE(ShoulderDistance(*cup, kLeftShoulderXy), k == ExperimentKind::kRejectPickPlace
                                                             ? kTopGraspUnreachable
                                                             : kSideGraspUnreachable);
      ++per_cup[inst.unreachable_object.back() - '1'];
      for (const MovableObject& o : inst.scene.objects) {
        if (o.name != cup->name) {
          EXPECT_LT(ShoulderDistance(o, kLeftShoulderXy), 0.7);
        }
      }
    }
  }
  // Every type of the paper (first, second, third cup unreachable) occurs.
  for (int n : per_cup) EXPECT_GT(n, 10);

  const Scene base = Base(ExperimentKind::kRejectFillGlass);
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const ExperimentInstance inst = GenerateInstance(ExperimentKind::kRejectFillGlass, base, seed);
    ASSERT_EQ(inst.unreachable_object, "bottle");
    EXPECT_GE(ShoulderDistance(*inst.scene.FindObject("bottle"), kRightShoulderXy),
              kSideGraspUnreachable);
  }
}

}  // namespace
}  // namespace ctamp
