#pragma once

// The small framework every `ctamp` subcommand uses: a subcommand registers one action that
// returns the process exit code (0 solved/consistent/ok, 1 a normal negative answer,
// 2 bad input, 3 internal error, 130 interrupted by SIGINT; see docs/CLI.md).

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace ctamp::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitNegative = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInternal = 3;
/// Stopped by SIGINT (Ctrl-C) with its partial results written: 128 + SIGINT, the shell's
/// convention.
inline constexpr int kExitInterrupted = 130;

/// Accepts the digits of a non-negative integer only. CLI11 reads "-1" into an unsigned
/// option as 2^64 - 1; seeds take this check so that a negative seed is refused. No
/// description: `--help` already shows the option's type (UINT), not "UINT:UINT".
inline const CLI::Validator kNonNegativeInteger(
    [](const std::string& text) -> std::string {
      if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
        return "'" + text + "' is not a non-negative integer";
      }
      return {};
    },
    "");

/// Makes `action` the body of subcommand `sub`; its return value becomes the exit code.
void SetAction(CLI::App* sub, std::function<int()> action);

// One registration function per command family, each in its own *_command.cc.
void AddKinmapCommand(CLI::App& app);
void AddRobotCommand(CLI::App& app);
void AddFilterCommand(CLI::App& app);
void AddSceneCommand(CLI::App& app);
void AddSolveCommand(CLI::App& app);
void AddDemoCommand(CLI::App& app);
void AddExperimentCommand(CLI::App& app);
void AddViewCommand(CLI::App& app);
/// `plan` and `pddl` (plan_command.cc).
void AddPlanCommand(CLI::App& app);
void AddServeCommand(CLI::App& app);

}  // namespace ctamp::cli
