#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>

namespace ctamp {

/// One of the robot's two arms. The paper's "side" parameter (left_hand / right_hand).
enum class Arm { kLeft, kRight };

inline constexpr Arm kBothArms[] = {Arm::kLeft, Arm::kRight};

/// "left" or "right".
std::string_view ToString(Arm arm);
/// "left_hand" or "right_hand", as in the action language.
std::string_view HandName(Arm arm);
/// Parses "left", "right", "left_hand", "right_hand"; nullopt otherwise.
std::optional<Arm> ParseArm(std::string_view text);
/// The other arm.
inline Arm Other(Arm arm) { return arm == Arm::kLeft ? Arm::kRight : Arm::kLeft; }
/// 0 for the left arm, 1 for the right, for arrays indexed by arm.
inline int Index(Arm arm) { return arm == Arm::kLeft ? 0 : 1; }

/// Number of joints of each arm chain.
inline constexpr int kArmDofs = 7;
/// Joint angles of one arm, in chain order from the base, radians.
using JointVector = Eigen::Matrix<double, kArmDofs, 1>;

}  // namespace ctamp
