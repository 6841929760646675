// Fuzz target of the sequence parser (ParseSequence, src/ctamp/symbolic): every input is
// parsed against each shipped scene. Contract: it parses or throws InputError; anything else
// is a bug (docs/RELIABILITY.md, "Fuzzing").

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ctamp/common/error.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

namespace {

const std::vector<ctamp::Scene>& ShippedScenes() {
  static const std::vector<ctamp::Scene> scenes = [] {
    std::vector<ctamp::Scene> s;
    for (const char* name : {"stacking", "pick_place", "fill_glass", "regrasp"}) {
      s.push_back(ctamp::LoadScene(std::filesystem::path(CTAMP_DATA_DIR) / "scenes" /
                                   (std::string(name) + ".yaml")));
    }
    return s;
  }();
  return scenes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const ctamp::Scene& scene : ShippedScenes()) {
    try {
      (void)ctamp::ParseSequence(text, "fuzz.txt", scene);
    } catch (const ctamp::InputError&) {
    }
  }
  return 0;
}
