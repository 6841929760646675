// `ctamp`: parses the command line and dispatches; every command lives in its *_command.cc.
// Only this file catches exceptions and maps them to exit codes.

#include <cstdio>
#include <exception>
#include <new>

#include "ctamp/cli/command.h"
#include "ctamp/common/error.h"

namespace ctamp::cli {
namespace {
int g_exit_code = kExitOk;
}  // namespace

void SetAction(CLI::App* sub, std::function<int()> action) {
  sub->callback([action = std::move(action)] { g_exit_code = action(); });
}

void AddRobotOptions(CLI::App* sub, RobotFiles* files) {
  sub->add_option("--robot", files->urdf, "robot URDF (default: the shipped two-arm torso)");
  sub->add_option("--profile", files->profile, "robot profile YAML (arms, TCP, hand)");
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  } catch (const ctamp::InputError& e) {
    std::fprintf(stderr, "ctamp: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "ctamp: internal error: out of memory\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ctamp: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return g_exit_code;
}
