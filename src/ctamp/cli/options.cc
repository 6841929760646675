#include "ctamp/cli/options.h"

#include <cstdio>

#include "ctamp/common/error.h"

namespace ctamp::cli {

void AddRobotOptions(CLI::App* sub, RobotFiles* files) {
  sub->add_option("--robot", files->urdf, "robot URDF (default: the shipped two-arm torso)");
  sub->add_option("--profile", files->profile,
                  "robot profile YAML: arms, TCP, hand (default: FOO.profile.yaml beside "
                  "--robot FOO.urdf)");
  sub->add_option("--package-path", files->package_paths,
                  "a folder where package:// mesh URIs are looked up (repeatable; then "
                  "ROS_PACKAGE_PATH)");
  sub->add_option("--srdf", files->srdf,
                  "MoveIt SRDF whose disable_collisions pairs are never checked (default: "
                  "sampled pairs for a mesh robot)");
}

void AddJsonOption(CLI::App* sub, bool* json) {
  sub->add_flag("--json", *json, "print the result as JSON (docs/formats/results.md)");
}

void AddProblemOptions(CLI::App* sub, ProblemSpec* spec, bool with_sequence, bool required) {
  CLI::Option* scene =
      sub->add_option("--scene", spec->scene, "scene YAML, or a shipped scene name");
  if (required) scene->required();
  if (with_sequence) {
    CLI::Option* sequence =
        sub->add_option("--sequence", spec->sequence, "sequence file, or a shipped sequence name");
    if (required) sequence->required();
  }
  sub->add_option("--object", spec->objects,
                  "NAME=x,y,z,yaw: replace an object's initial pose (repeatable)");
}

void AddMapsOption(CLI::App* sub, std::string* maps) {
  sub->add_option("--maps", *maps, "kinematic map file (default: the cache, built if missing)");
}

void AddSearchOptions(CLI::App* sub, SearchOptions* options) {
  sub->add_option("--pick-samples", options->pick_samples, "grasp angles per pick")
      ->capture_default_str();
  sub->add_option("--place-samples", options->place_samples, "(x, y, θ) per place")
      ->capture_default_str();
  sub->add_option("--regrasp-samples", options->regrasp_samples, "(x, y, z, θ) per place_regrasp")
      ->capture_default_str();
  sub->add_option("--pour-samples", options->pour_samples, "TCP positions per pour_prepare")
      ->capture_default_str();
  sub->add_option("--stack-samples", options->stack_samples,
                  "θ per stack when orientations need not match")
      ->capture_default_str();
  sub->add_option("--ik-alternatives", options->ik_alternatives,
                  "collision-aware IK choice: further IK solutions (other arm angles) tried when "
                  "the closest collides (0: the paper's greedy choice)")
      ->capture_default_str();
  sub->add_option("--path-time-limit", options->path_time_limit_s,
                  "seconds for one path-planning call")
      ->capture_default_str();
  // Callbacks, not "--no-lookahead{false}" flags: `--help` would show the "{false}".
  sub->add_flag_callback(
      "--no-lookahead", [options] { options->lookahead = false; },
      "saf: no look-ahead (prune an instance whose next action has no instance inside the "
      "domains)");
  sub->add_flag_callback(
      "--no-filter-after-checks", [options] { options->filter_after_checks = false; },
      "saf: filter before the IK and collision tests, as Algorithm 2");
  sub->add_flag_callback(
      "--no-adaptive-filter", [options] { options->adaptive_filter = false; },
      "saf: filter every assignment, also where the search has not backtracked");
  sub->add_flag("--lazy-domain-list", options->lazy_domain_list,
                "saf: a filtering of a domain list stops at the first domain that stays "
                "consistent (off by default: slower as it stands)");
  sub->add_flag_callback(
      "--no-backjump", [options] { options->backjump = false; },
      "saf: chronological backtracking instead of culprit-directed backjumping");
  sub->add_flag_callback(
      "--no-linearize-memory", [options] { options->linearize_memory = false; },
      "saf: linearise the kinematic maps anew at every request instead of answering repeated "
      "ones from memory");
}

Arm ParseArmOption(const std::string& text) {
  const std::optional<Arm> arm = ParseArm(text);
  if (!arm) throw InputError("--arm", 0, "arm", "expected left or right, got '" + text + "'");
  return *arm;
}

void PrintJson(const nlohmann::json& json) { std::printf("%s\n", json.dump(2).c_str()); }

void PrintJson(const nlohmann::ordered_json& json) { std::printf("%s\n", json.dump(2).c_str()); }

}  // namespace ctamp::cli
