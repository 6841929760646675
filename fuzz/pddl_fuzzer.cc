// Fuzz target of the PDDL reader (src/ctamp/pddl): every input is parsed as a domain, as a
// problem of the shipped Blocksworld and rooms test domains, and as a plan file; a domain that
// parses is written and read back, and must come back the same text. Contract: each parses or
// throws InputError; anything else is a bug (docs/RELIABILITY.md, "Fuzzing").

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "ctamp/common/error.h"
#include "ctamp/pddl/pddl.h"

namespace {

const std::vector<ctamp::pddl::Domain>& TestDomains() {
  static const std::vector<ctamp::pddl::Domain> domains = [] {
    const std::filesystem::path dir = std::filesystem::path(CTAMP_TEST_DATA_DIR) / "pddl";
    std::vector<ctamp::pddl::Domain> d;
    for (const char* name : {"blocksworld_domain.pddl", "rooms_domain.pddl"}) {
      d.push_back(ctamp::pddl::LoadDomain(dir / name));
    }
    return d;
  }();
  return domains;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ctamp::pddl::Domain domain = ctamp::pddl::ParseDomain(text, "fuzz.pddl");
    const std::string written = ctamp::pddl::WriteDomain(domain);
    if (ctamp::pddl::WriteDomain(ctamp::pddl::ParseDomain(written, "written.pddl")) != written) {
      std::abort();  // the writer's output must read back as the same domain
    }
  } catch (const ctamp::InputError&) {
  }
  for (const ctamp::pddl::Domain& domain : TestDomains()) {
    try {
      const ctamp::pddl::Problem problem = ctamp::pddl::ParseProblem(text, "fuzz.pddl", domain);
      const std::string written = ctamp::pddl::WriteProblem(problem);
      const ctamp::pddl::Problem again = ctamp::pddl::ParseProblem(written, "written.pddl", domain);
      if (ctamp::pddl::WriteProblem(again) != written) std::abort();
      // Grounding is polynomial in the objects: bounded so that one input stays quick.
      if (problem.objects.size() <= 12) (void)ctamp::pddl::Ground(domain, problem);
    } catch (const ctamp::InputError&) {
    }
  }
  try {
    (void)ctamp::pddl::ParsePlan(text, "fuzz.plan");
  } catch (const ctamp::InputError&) {
  }
  return 0;
}
