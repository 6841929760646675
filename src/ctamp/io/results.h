#pragma once

// The results of ctamp's computations as JSON (docs/formats/results.md): one serialiser per
// result type, each document starting with "format" and "version" like a solution. `ctamp
// ... --json`, a service's answers and Python's to_dict() all call these, so that one result
// has one shape everywhere. Times are in seconds (`*_time_s`); a culprit is described by the
// same keys in every result (culprit_action, culprit_line, culprit_text, culprit_finals,
// culprit_final_lines), null or empty when there is none.

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>

#include "ctamp/kinmap/build_maps.h"
#include "ctamp/kinmap/check_maps.h"
#include "ctamp/kinmap/kinematic_maps.h"
#include "ctamp/reasoner/filter_report.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/robot/robot_model.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {

/// The version of every result document of this file.
inline constexpr int kResultsVersion = 1;

/// The result of one solve (SolveSequence): format "ctamp-solve-result".
/// @param sequence  the sequence solved (its file, its culprit's line and text)
/// @param scene     the scene it was solved in
/// @param options   the search options used (algorithm, seed)
nlohmann::ordered_json SolveReportToJson(const SolveReport& report, const Scene& scene,
                                         const Sequence& sequence, const SearchOptions& options);

/// The result of one filtering (FilterSequence): format "ctamp-filter-result", with per
/// variable the union of its intervals over the kept domains.
nlohmann::ordered_json FilterReportToJson(const FilterReport& report, const Scene& scene,
                                          const Sequence& sequence);

/// A kinematic map build (BuildKinematicMaps): format "ctamp-kinmap-build".
nlohmann::ordered_json KinmapBuildToJson(const KinmapSummary& summary, const RobotModel& robot,
                                         const std::filesystem::path& file);

/// A map file's header and per-pair counts: format "ctamp-kinmap-info".
nlohmann::ordered_json KinmapInfoToJson(const KinematicMaps& maps,
                                        const std::filesystem::path& file);

/// A conservativeness check (CheckKinematicMaps): format "ctamp-kinmap-check".
/// @param exact_ik  both arms' IK is analytic (the check is then exact)
/// @param reference_ik  the IK the check ran per arm (IkSolver::Name: "analytic_srs", or
///                      "reference" for MakeReferenceIk's search)
nlohmann::ordered_json KinmapCheckToJson(const CheckSummary& summary, const CheckOptions& options,
                                         bool exact_ik,
                                         const std::array<std::string_view, 2>& reference_ik);

}  // namespace ctamp
