// Using ctamp as a library: load the default robot and its kinematic maps, a scene and an
// action sequence; check the sequence by filtering alone (§VI-A), then solve it with
// SearchAndFilter (Alg. 2) and print both summaries. Quoted in the README; built against the
// installed package and run by tests/cli/package_test.sh.
//
// Usage: solve_sequence [SCENE SEQUENCE [MAPS]]
//   SCENE, SEQUENCE  files (default: the shipped stacking scene and sequence)
//   MAPS             a kinematic map file (default: the cache, built on first use)
#include <iostream>

#include "ctamp/common/data_dir.h"
#include "ctamp/constraints/build_network.h"
#include "ctamp/filter/filter.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

int main(int argc, char** argv) {
  const std::filesystem::path data = ctamp::DataDir();
  const std::filesystem::path scene_file = argc > 2 ? argv[1] : data / "scenes/stacking.yaml";
  const std::filesystem::path sequence_file = argc > 2 ? argv[2] : data / "sequences/stacking.txt";
  const std::filesystem::path maps_file = argc > 3 ? argv[3] : "";
  try {
    // The robot (empty paths: the shipped default), its maps and IK solvers, loaded once.
    const auto setup = ctamp::LoadRobotSetup("", "", maps_file);
    const ctamp::Scene scene = ctamp::LoadScene(scene_file);
    const ctamp::Sequence sequence = ctamp::LoadSequence(sequence_file, scene);

    // Filtering alone: is the sequence geometrically consistent at all?
    const ctamp::ConstraintNetwork network = ctamp::BuildNetwork(scene, sequence);
    ctamp::DomainList domains = ctamp::InitialDomains(network);
    const ctamp::FilterSummary filtered =
        ctamp::FilterDomainList(network, setup->maps, ctamp::FilterOptions{}, &domains);
    std::cout << "filter: " << filtered.BriefReport() << "\n";

    // The search: grasps, placements, configurations and collision-free paths.
    ctamp::SolveOptions options;
    options.search.algorithm = ctamp::Algorithm::kSaf;
    const ctamp::SolveReport report = ctamp::SolveSequence(*setup, scene, sequence, options);
    const ctamp::SearchSummary& summary = report.result.summary;
    std::cout << "solve:  " << summary.BriefReport() << "\n";
    return summary.outcome == ctamp::SearchOutcome::kSolved ? 0 : 1;
  } catch (const std::exception& e) {  // ctamp::InputError: bad file, with file, line, field
    std::cerr << "solve_sequence: " << e.what() << "\n";
    return 2;
  }
}
