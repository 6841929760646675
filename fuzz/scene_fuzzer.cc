// Fuzz target of the scene loader (ParseScene, src/ctamp/scene). Contract: any YAML text
// loads or throws InputError; anything else is a bug (docs/RELIABILITY.md, "Fuzzing").

#include <cstddef>
#include <cstdint>
#include <string>

#include "ctamp/common/error.h"
#include "ctamp/scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  try {
    (void)ctamp::ParseScene(yaml, "fuzz.yaml");
  } catch (const ctamp::InputError&) {
  }
  return 0;
}
