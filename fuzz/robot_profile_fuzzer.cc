// Fuzz target of the robot profile loader (RobotModel::Parse, src/ctamp/robot): the input is
// a profile YAML, loaded with the shipped URDF. Contract: it loads or throws InputError;
// anything else is a bug (docs/RELIABILITY.md, "Fuzzing").

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "ctamp/common/error.h"
#include "ctamp/robot/robot_model.h"

namespace {

const std::filesystem::path kUrdf =
    std::filesystem::path(CTAMP_DATA_DIR) / "robots" / "justin_torso.urdf";

const std::string& ShippedUrdf() {
  static const std::string text = [] {
    std::ifstream in(kUrdf, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string profile(reinterpret_cast<const char*>(data), size);
  try {
    (void)ctamp::RobotModel::Parse(ShippedUrdf(), kUrdf, profile, "fuzz.profile.yaml");
  } catch (const ctamp::InputError&) {
  }
  return 0;
}
