#include "ctamp/robot/reference_ik.h"

#include <optional>

#include "ctamp/common/error.h"
#include "ctamp/robot/numeric_ik.h"
#include "ctamp/robot/semi_analytic_ik.h"
#include "ctamp/robot/srs_ik.h"
#include "ctamp/robot/ur_ik.h"

namespace ctamp {
namespace {

class ReferenceIk final : public IkSolver {
 public:
  ReferenceIk(const RobotModel& robot, Arm a, const ReferenceIkOptions& options)
      : numeric_(robot, a,
                 {.max_iterations = 300, .restarts = options.restarts, .seed = 0x2efe2e}) {
    if (const std::optional<SemiAnalyticGeometry> g = DetectSemiAnalyticGeometry(robot, a)) {
      semi_ = std::make_unique<SemiAnalyticIk>(
          robot, a, *g,
          SemiAnalyticIkOptions{.sweep_samples = options.sweep_samples,
                                .closest_samples = 96,
                                .alternative_samples = 96});
    }
  }

  bool HasSolution(const Eigen::Isometry3d& X_WT) const override {
    if (semi_ && semi_->ProvablyUnreachable(X_WT)) return false;  // exact
    return (semi_ && semi_->HasSolution(X_WT)) || numeric_.HasSolution(X_WT);
  }
  std::optional<JointVector> SolveClosest(const Eigen::Isometry3d& X_WT,
                                          const JointVector& q_near) const override {
    if (semi_ && semi_->ProvablyUnreachable(X_WT)) return std::nullopt;
    std::optional<JointVector> a = semi_ ? semi_->SolveClosest(X_WT, q_near) : std::nullopt;
    std::optional<JointVector> b = numeric_.SolveClosest(X_WT, q_near);
    if (!a) return b;
    if (!b) return a;
    return (*a - q_near).squaredNorm() <= (*b - q_near).squaredNorm() ? a : b;
  }
  bool IsAnalytic() const override { return false; }
  std::string_view Name() const override { return "reference"; }

 private:
  NumericIk numeric_;
  std::unique_ptr<SemiAnalyticIk> semi_;
};

}  // namespace

void ReferenceIkOptions::Validate() const {
  if (restarts < 0) throw InputError("ReferenceIkOptions", 0, "restarts", "must be >= 0");
  if (sweep_samples < 2) {
    throw InputError("ReferenceIkOptions", 0, "sweep_samples", "must be >= 2");
  }
}

std::unique_ptr<IkSolver> MakeReferenceIk(const RobotModel& robot, Arm a,
                                          const ReferenceIkOptions& options) {
  options.Validate();
  if (const std::optional<SrsGeometry> g = DetectSrsGeometry(robot, a)) {
    return std::make_unique<AnalyticSrsIk>(robot, a, *g);
  }
  if (const std::optional<UrGeometry> g = DetectUrGeometry(robot, a)) {
    return std::make_unique<AnalyticUrIk>(robot, a, *g);
  }
  return std::make_unique<ReferenceIk>(robot, a, options);
}

}  // namespace ctamp
