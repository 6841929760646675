// Fuzz target of the collision-mesh loader (LoadMesh, src/ctamp/robot/mesh.h, which reads
// files through assimp): the first byte picks the file's extension (STL, OBJ, DAE), the rest is
// its content. Contract: it loads or throws InputError; anything else is a bug
// (docs/RELIABILITY.md, "Fuzzing"). assimp reads from a path, so the input goes through a
// temporary file.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "ctamp/common/error.h"
#include "ctamp/robot/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kExtensions[] = {".stl", ".obj", ".dae"};
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("ctamp_mesh_fuzz_" + std::to_string(::getpid()) + kExtensions[data[0] % 3]);
  {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    (void)ctamp::LoadMesh(file, Eigen::Vector3d::Ones());
  } catch (const ctamp::InputError&) {
  }
  std::filesystem::remove(file);
  return 0;
}
