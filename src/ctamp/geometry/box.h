#pragma once

#include <Eigen/Core>

namespace ctamp {

/// An axis-aligned box [lo, hi] in the world frame, e.g. the interval of a TCP position.
struct Box3 {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();

  /// True when p lies in the box, boundary included, with `slack` added on every side.
  bool Contains(const Eigen::Vector3d& p, double slack = 0.0) const {
    return (p.array() >= lo.array() - slack).all() && (p.array() <= hi.array() + slack).all();
  }
  /// hi - lo.
  Eigen::Vector3d Size() const { return hi - lo; }
};

}  // namespace ctamp
