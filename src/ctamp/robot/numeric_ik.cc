#include "ctamp/robot/numeric_ik.h"

#include <cmath>
#include <limits>
#include <random>

#include "ctamp/common/error.h"

namespace ctamp {

void NumericIkOptions::Validate() const {
  if (max_iterations <= 0) throw InputError("NumericIkOptions", 0, "max_iterations", "must be > 0");
  if (restarts < 0) throw InputError("NumericIkOptions", 0, "restarts", "must be >= 0");
  if (max_solutions <= 0) throw InputError("NumericIkOptions", 0, "max_solutions", "must be > 0");
  if (!(position_tolerance > 0) || !(rotation_tolerance > 0)) {
    throw InputError("NumericIkOptions", 0, "tolerance", "must be > 0");
  }
  if (!(damping >= 0) || !(max_step > 0)) {
    throw InputError("NumericIkOptions", 0, "damping/max_step", "must be >= 0 / > 0");
  }
}

NumericIk::NumericIk(const RobotModel& robot, Arm a, NumericIkOptions options)
    : robot_(robot), arm_(a), options_(options) {
  options_.Validate();
  lo_ = robot.arm(a).LowerLimits();
  hi_ = robot.arm(a).UpperLimits();
  starts_.push_back(0.5 * (lo_ + hi_));
  std::mt19937 rng(options_.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < options_.restarts; ++k) {
    JointVector q;
    for (int i = 0; i < kArmDofs; ++i) q[i] = lo_[i] + u(rng) * (hi_[i] - lo_[i]);
    starts_.push_back(q);
  }
}

std::optional<JointVector> NumericIk::Descend(const Eigen::Isometry3d& X_WT,
                                              const JointVector& q_start) const {
  JointVector q = q_start.cwiseMax(lo_).cwiseMin(hi_);
  Eigen::Matrix<double, 6, kArmDofs> J;
  Eigen::Matrix<double, 6, 1> e;
  double last_error = std::numeric_limits<double>::infinity();
  int stalled = 0;
  const double lambda2 = options_.damping * options_.damping;
  for (int it = 0; it < options_.max_iterations; ++it) {
    const Eigen::Isometry3d X = robot_.TcpPoseAndJacobian(arm_, q, &J);
    e.head<3>() = X_WT.translation() - X.translation();
    const Eigen::AngleAxisd d(X_WT.linear() * X.linear().transpose());
    e.tail<3>() = d.angle() * d.axis();
    const double ep = e.head<3>().norm(), er = e.tail<3>().norm();
    if (ep < options_.position_tolerance && er < options_.rotation_tolerance) return q;
    const double err = ep + er;
    stalled = err > 0.999 * last_error ? stalled + 1 : 0;
    if (stalled > 15) return std::nullopt;  // stuck on a limit or in a local minimum
    last_error = std::min(last_error, err);
    // Less damping close to the solution: quadratic convergence at the end.
    const double l2 = lambda2 * std::min(1.0, err);
    const Eigen::Matrix<double, 6, 6> A =
        J * J.transpose() + l2 * Eigen::Matrix<double, 6, 6>::Identity();
    JointVector dq = J.transpose() * A.ldlt().solve(e);
    const double norm = dq.cwiseAbs().maxCoeff();
    if (norm > options_.max_step) dq *= options_.max_step / norm;
    q = (q + dq).cwiseMax(lo_).cwiseMin(hi_);
  }
  return std::nullopt;
}

std::optional<JointVector> NumericIk::Solve(const Eigen::Isometry3d& X_WT,
                                            const JointVector& q_near, int max_solutions) const {
  std::optional<JointVector> best;
  double best_cost = std::numeric_limits<double>::infinity();
  int found = 0;
  const auto attempt = [&](const JointVector& start) {
    const std::optional<JointVector> q = Descend(X_WT, start);
    if (!q) return;
    ++found;
    const double cost = (*q - q_near).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best = q;
    }
  };
  attempt(q_near);
  // A solution reached from q_near itself is taken as the closest: descent from there moves
  // little, and restarts would multiply the cost of the common case.
  if (found > 0) return best;
  for (const JointVector& s : starts_) {
    attempt(s);
    if (found >= max_solutions) break;
  }
  return best;
}

bool NumericIk::HasSolution(const Eigen::Isometry3d& X_WT) const {
  return Solve(X_WT, starts_.front(), 1).has_value();
}

std::optional<JointVector> NumericIk::SolveClosest(const Eigen::Isometry3d& X_WT,
                                                   const JointVector& q_near) const {
  return Solve(X_WT, q_near, options_.max_solutions);
}

std::vector<JointVector> NumericIk::AlternativeSolutions(const Eigen::Isometry3d& X_WT,
                                                         const JointVector& q_near,
                                                         const JointVector& closest,
                                                         int count) const {
  std::vector<JointVector> found;
  for (const JointVector& s : starts_) {
    if (std::optional<JointVector> q = Descend(X_WT, s)) found.push_back(*q);
  }
  return PickDistinctSolutions(std::move(found), q_near, closest, count);
}

}  // namespace ctamp
