// `ctamp`: parses the command line and dispatches; every command lives in its *_command.cc.
// Only this file catches exceptions and maps them to exit codes.

#include <cstdio>
#include <exception>
#include <new>
#include <regex>
#include <string>

#include "ctamp/cli/command.h"
#include "ctamp/common/error.h"
#include "ctamp/common/interrupt.h"

namespace ctamp::cli {
namespace {
int g_exit_code = kExitOk;

// CLI11's messages in the `FILE[:LINE]: WHAT` form of every other bad input (the option stands
// for the file), on one line: "Could not convert: --runs = abc" becomes
// "--runs: 'abc' is not a valid value"; messages that name no option get "arguments: ".
std::string FormatParseError(const CLI::ParseError& e) {
  const std::string what = e.what();
  std::smatch m;
  static const std::regex kConvert(R"(^Could not convert: (\S+) = (.*)$)");
  static const std::regex kRequired(R"(^(\S+) is required$)");
  static const std::regex kNamed(R"(^(-{1,2}[A-Za-z0-9][\w-]*|[A-Z][A-Z_]*): .*)");
  if (std::regex_match(what, m, kConvert)) {
    return m[1].str() + ": '" + m[2].str() + "' is not a valid value";
  }
  if (std::regex_match(what, m, kRequired)) return m[1].str() + ": is required";
  if (std::regex_match(what, kNamed)) return what;
  return "arguments: " + what;
}
}  // namespace

void SetAction(CLI::App* sub, std::function<int()> action) {
  sub->callback([action = std::move(action)] { g_exit_code = action(); });
}

}  // namespace ctamp::cli

int main(int argc, char** argv) {
  using namespace ctamp::cli;
  CLI::App app{
      "ctamp: the geometric reasoner of combined task and motion planning.\n"
      "Decides whether a symbolic action sequence can be executed by a two-arm robot and,\n"
      "if it can, returns grasps, placements, configurations and paths."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ctamp 0.1.0");
  AddRobotCommand(app);
  AddKinmapCommand(app);
  AddFilterCommand(app);
  AddSceneCommand(app);
  AddSolveCommand(app);
  AddDemoCommand(app);
  AddExperimentCommand(app);
  AddViewCommand(app);
  AddPlanCommand(app);
  AddServeCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "ctamp: error: %s (see --help)\n", FormatParseError(e).c_str());
    return kExitBadInput;
  } catch (const ctamp::InputError& e) {
    std::fprintf(stderr, "ctamp: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const ctamp::InterruptedError& e) {
    std::fprintf(stderr, "ctamp: interrupted: %s\n", e.what());
    return kExitInterrupted;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "ctamp: internal error: out of memory\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ctamp: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return g_exit_code;
}
