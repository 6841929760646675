#pragma once

// A fake IkSolver for the kinmap tests and benchmarks: a closed-form feasibility rule with the
// features real arms show (a hollow reach ball, approach directions that narrow towards the
// edge of the workspace, partial and full arcs of feasible angles), exact by construction, and
// a spherical-wrist distance condition so that the build's wrist filter can be exercised.

#include <Eigen/Geometry>
#include <cmath>
#include <optional>

#include "ctamp/kinmap/build_maps.h"
#include "ctamp/robot/ik.h"

namespace ctamp {

class FakeArmIk final : public IkSolver {
 public:
  /// @param p_WS shoulder, @param reach outer radius of the TCP ball.
  FakeArmIk(const Eigen::Vector3d& p_WS, double reach) : p_WS_(p_WS), reach_(reach) {}

  /// The wrist condition this fake obeys: |p_WS - X_WT * p_TW| in [d_min, d_max].
  WristFilter Wrist() const {
    return {
        .p_WS = p_WS_, .p_TW = Eigen::Vector3d(0, 0, -0.12), .d_min = 0.1, .d_max = reach_ - 0.1};
  }

  bool HasSolution(const Eigen::Isometry3d& X_WT) const override {
    const Eigen::Vector3d d = X_WT.translation() - p_WS_;
    const double dist = d.norm();
    if (dist > reach_ || dist < 0.15) return false;
    const WristFilter w = Wrist();
    const double dw = (X_WT * w.p_TW - p_WS_).norm();
    if (dw < w.d_min || dw > w.d_max) return false;
    const Eigen::Vector3d radial = d / dist;
    const Eigen::Vector3d z_T = X_WT.linear().col(2);
    const Eigen::Vector3d x_T = X_WT.linear().col(0);
    // The approach must point away from the shoulder, more so far out.
    if (z_T.dot(radial) < -0.4 + 1.1 * dist / reach_) return false;
    // The hand's x axis must not point back at the body, with a limit varying over space.
    Eigen::Vector3d tangent(d.x(), d.y(), 0);
    tangent =
        tangent.norm() > 1e-9 ? Eigen::Vector3d(tangent.normalized()) : Eigen::Vector3d::UnitX();
    return x_T.dot(tangent) >= -0.3 + 0.5 * radial.z();
  }

  /// A fake: returns q_near whenever a solution exists.
  std::optional<JointVector> SolveClosest(const Eigen::Isometry3d& X_WT,
                                          const JointVector& q_near) const override {
    if (!HasSolution(X_WT)) return std::nullopt;
    return q_near;
  }

  bool IsAnalytic() const override { return true; }

 private:
  Eigen::Vector3d p_WS_;
  double reach_;
};

/// Two fake arms, shoulders at (0, ±shoulder_y, 1.4) with reach 0.6, with or without the wrist
/// filter. The right arm is the left one's mirror image with D = diag(1, -1, 1) (the rule of
/// FakeArmIk is invariant under it), but mirror_D is left unset.
inline std::array<ArmSetup, 2> FakeArmSetups(bool wrist_filter, double shoulder_y = 0.25) {
  std::array<ArmSetup, 2> arms;
  const double reach = 0.6;
  for (int a = 0; a < 2; ++a) {
    const Eigen::Vector3d p_WS(0.0, a == 0 ? shoulder_y : -shoulder_y, 1.4);
    arms[a].p_W_shoulder = p_WS;
    arms[a].reach = reach;
    arms[a].make_ik = [p_WS, reach] { return std::make_unique<FakeArmIk>(p_WS, reach); };
    if (wrist_filter) arms[a].wrist = FakeArmIk(p_WS, reach).Wrist();
  }
  return arms;
}

}  // namespace ctamp
