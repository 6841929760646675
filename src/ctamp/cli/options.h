#pragma once

// The options several commands share, registered by one function each so that a flag means
// the same everywhere (docs/CLI.md): --robot/--profile, --json, --scene/--sequence/--object,
// --maps and the search options. Each maps flags to the fields of a library struct; the
// library validates the fields.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "ctamp/problem/problem.h"
#include "ctamp/robot/arm.h"
#include "ctamp/search/search.h"

namespace ctamp::cli {

/// Adds --robot (the URDF) and --profile (default: the profile beside the URDF) to `sub`.
void AddRobotOptions(CLI::App* sub, RobotFiles* files);

/// Adds --json: print the command's result as JSON (docs/formats/results.md) instead of text.
void AddJsonOption(CLI::App* sub, bool* json);

/// Adds --scene, --sequence (unless `with_sequence` is false) and the repeatable --object.
/// `required`: --scene (and --sequence) must be given.
void AddProblemOptions(CLI::App* sub, ProblemSpec* spec, bool with_sequence, bool required);

/// Adds --maps: a kinematic map file, default the cache (built when missing).
void AddMapsOption(CLI::App* sub, std::string* maps);

/// Adds the options of one search that `solve` and `experiment` share: the samples per action
/// (--pick-samples, --place-samples, --regrasp-samples, --pour-samples, --stack-samples),
/// --ik-alternatives, --path-time-limit and --no-lookahead.
void AddSearchOptions(CLI::App* sub, SearchOptions* options);

/// "left" or "right".
/// @throws InputError ("--arm") otherwise.
Arm ParseArmOption(const std::string& text);

/// Prints `json` to standard output, indented by 2, with a final newline.
void PrintJson(const nlohmann::json& json);
/// As PrintJson, keeping the keys in insertion order.
void PrintJson(const nlohmann::ordered_json& json);

}  // namespace ctamp::cli
