// Fuzz target of the goal reader of `ctamp plan` (ParseGoal, src/ctamp/task/goal.h): every
// input is parsed as a goal (a goal file, or a scene with a `goal:` section) against each
// shipped problem's scene; a goal that parses is made into the planning problem (MakeProblem),
// which must write as PDDL and read back to the same text, and is grounded. Contract: each
// parses or throws InputError; anything else is a bug (docs/RELIABILITY.md, "Fuzzing").

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "ctamp/common/error.h"
#include "ctamp/pddl/pddl.h"
#include "ctamp/scene/scene.h"
#include "ctamp/task/domain.h"
#include "ctamp/task/goal.h"

namespace {

const std::vector<ctamp::Scene>& ProblemScenes() {
  static const std::vector<ctamp::Scene> scenes = [] {
    const std::filesystem::path dir = std::filesystem::path(CTAMP_DATA_DIR) / "problems";
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    std::vector<ctamp::Scene> s;
    for (const auto& file : files) s.push_back(ctamp::LoadScene(file));
    return s;
  }();
  return scenes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  const ctamp::pddl::Domain& domain = ctamp::task::MakeDomain();
  for (const ctamp::Scene& scene : ProblemScenes()) {
    try {
      const ctamp::task::Goal goal = ctamp::task::ParseGoal(yaml, "fuzz.yaml", scene);
      const ctamp::pddl::Problem problem = ctamp::task::MakeProblem(scene, goal);
      const std::string written = ctamp::pddl::WriteProblem(problem);
      const ctamp::pddl::Problem again = ctamp::pddl::ParseProblem(written, "written.pddl", domain);
      if (ctamp::pddl::WriteProblem(again) != written) std::abort();
      (void)ctamp::pddl::Ground(domain, problem);
    } catch (const ctamp::InputError&) {
    }
  }
  return 0;
}
