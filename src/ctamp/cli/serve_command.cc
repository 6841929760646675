// `ctamp serve`: the JSON-RPC 2.0 service (docs/service.md). This file only wires options to
// src/ctamp/service/: the robot and maps are loaded once, then requests are served on
// stdin/stdout or on --listen until end of input, a `shutdown` request, SIGTERM or SIGINT.

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ctamp/cli/command.h"
#include "ctamp/cli/options.h"
#include "ctamp/common/data_dir.h"
#include "ctamp/common/error.h"
#include "ctamp/problem/problem.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/service/methods.h"
#include "ctamp/service/security.h"
#include "ctamp/service/server.h"
#include "ctamp/service/transport.h"

namespace ctamp::cli {
namespace {

namespace fs = std::filesystem;

struct ServeArgs {
  RobotFiles robot;
  std::string maps;
  std::string listen;
  std::string token_file;
  std::vector<std::string> roots;
  service::ServerOptions server;
  service::TransportOptions transport;
};

int RunServe(ServeArgs& args) {
  using namespace ctamp::service;
  std::optional<ListenAddress> address;
  if (!args.listen.empty()) address = ParseListenAddress(args.listen);
  if (address && !address->local && args.token_file.empty()) {
    throw InputError("--listen", 0, "listen",
                     "'" + args.listen +
                         "' is reachable from other machines: give --token-file too, or "
                         "listen on 127.0.0.1, [::1] or a Unix socket");
  }
  if (!args.token_file.empty()) args.server.token = ReadTokenFile(args.token_file);
  if (args.transport.max_request_bytes < 64) {
    throw InputError("--max-request-bytes", 0, "max_request_bytes", "must be >= 64");
  }
  args.server.Validate();
  std::vector<fs::path> roots(args.roots.begin(), args.roots.end());
  if (roots.empty()) roots = {DataDir(), fs::current_path()};
  const AllowedRoots allowed(roots);

  const auto t0 = std::chrono::steady_clock::now();
  const RobotFiles files = ResolveRobotFiles(args.robot);
  const std::unique_ptr<RobotSetup> setup = LoadRobotSetup(files.urdf, files.profile, args.maps);
  const double load_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "ctamp serve: robot %s and its maps loaded in %.2f s\n",
               setup->robot.name().c_str(), load_s);

  WakePipe wake;
  WakeOnStopSignals(&wake);
  Server server(MakeMethods({.setup = setup.get(), .robot_files = files, .roots = &allowed}),
                args.server);
  if (!address) {
    ServeStdio(server, wake, args.transport);
    return kExitOk;
  }
  args.transport.on_listening = [](const std::string& where) {
    std::fprintf(stderr, "ctamp serve: listening on %s\n", where.c_str());
    std::fflush(stderr);
  };
  ServeListener(server, wake, *address, args.transport);
  std::fprintf(stderr, "ctamp serve: stopped\n");
  return kExitOk;
}

}  // namespace

void AddServeCommand(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* sub = app.add_subcommand(
      "serve",
      "answer JSON-RPC 2.0 requests (filter, solve, plan, robot_info, shutdown), one per line, on "
      "stdin/stdout or --listen; the robot and its maps are loaded once (docs/service.md)");
  AddRobotOptions(sub, &args->robot);
  AddMapsOption(sub, &args->maps);
  sub->add_option("--listen", args->listen,
                  "127.0.0.1:PORT, [::1]:PORT (0: any free port, printed on stderr), or "
                  "unix:PATH (mode 0600); another address needs --token-file");
  sub->add_option("--token-file", args->token_file,
                  "owner-only file whose first line every request must carry as params.token");
  sub->add_option("--root", args->roots,
                  "folder under which request files must lie (repeatable; default: the shipped "
                  "data and the working folder)");
  sub->add_option("--workers", args->server.workers, "worker threads (0: one per core)")
      ->capture_default_str();
  sub->add_option("--queue", args->server.queue_capacity,
                  "requests waiting at most; more are answered busy (-32000)")
      ->capture_default_str();
  sub->add_option("--deadline", args->server.deadline_s,
                  "seconds by which a request is answered (a request's `deadline` may ask less)")
      ->capture_default_str();
  sub->add_option("--max-request-bytes", args->transport.max_request_bytes,
                  "longest request line accepted")
      ->capture_default_str();
  sub->add_option("--max-depth", args->server.parse.max_depth,
                  "deepest nesting of a request accepted")
      ->capture_default_str();
  sub->add_option("--max-clients", args->transport.max_clients, "clients served at once")
      ->capture_default_str();
  sub->add_option("--grace", args->transport.grace_s,
                  "seconds running requests get to finish on SIGTERM or shutdown")
      ->capture_default_str();
  SetAction(sub, [args] { return RunServe(*args); });
}

}  // namespace ctamp::cli
