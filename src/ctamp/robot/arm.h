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

/// The most joints an arm chain has: the size of JointVector. An arm has 6 or 7 revolute
/// joints (ArmChain::dofs).
///
/// Why a fixed 7-vector for 6-DoF arms too, and not Eigen::Matrix<double, Dynamic, 1, 0, 7, 1>:
/// a 6-DoF arm's unused trailing entry is fixed at 0 (limits [0, 0]), so every module keeps
/// its fixed-size, allocation-free arithmetic and every JointVector::Zero() or `q[i]` stays
/// valid; a dynamic vector would make each of them a possible size mismatch across the robot,
/// scene, kinmap, motion, collision, viz and cli modules. The entry is never sampled or
/// planned: forward kinematics, the Jacobian and the IK use the arm's dofs only; the OMPL
/// space leaves out trailing joints whose limits are equal (motion/ompl_space.h); samplers
/// draw the entry inside [0, 0]; distances and interpolation see a constant 0; files (solution
/// JSON, scene initial_q, --joints) hold the arm's dofs numbers.
inline constexpr int kArmDofs = 7;
/// The fewest joints an arm chain may have.
inline constexpr int kMinArmDofs = 6;
/// Joint angles of one arm, in chain order from the base, radians. Entries from the arm's
/// dofs on are 0.
using JointVector = Eigen::Matrix<double, kArmDofs, 1>;

}  // namespace ctamp
