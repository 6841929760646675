#include "ctamp/robot/arm.h"

namespace ctamp {

std::string_view ToString(Arm arm) { return arm == Arm::kLeft ? "left" : "right"; }

std::string_view HandName(Arm arm) { return arm == Arm::kLeft ? "left_hand" : "right_hand"; }

std::optional<Arm> ParseArm(std::string_view text) {
  if (text == "left" || text == "left_hand") return Arm::kLeft;
  if (text == "right" || text == "right_hand") return Arm::kRight;
  return std::nullopt;
}

}  // namespace ctamp
