#pragma once

// Cooperative interruption (Ctrl-C). The signal handler only sets an atomic flag; long loops
// (the search, the experiments, the map build) poll the flag they are given in their options,
// as they poll their time limit, and stop with an "interrupted" outcome. Nothing unwinds
// through the signal handler or through C code (CLP, OMPL, FCL).

#include <atomic>
#include <stdexcept>

namespace ctamp {

/// The process-wide flag that the SIGINT handler of InstallInterruptHandler sets. Pass its
/// address to the options of the work that should stop on Ctrl-C (SearchOptions::interrupt,
/// KinmapOptions::interrupt); library code never reads it on its own.
std::atomic<bool>& InterruptFlag();

/// Installs the SIGINT handler: the first SIGINT sets InterruptFlag() and restores the
/// default action, so that a second SIGINT kills the process at once. Async-signal-safe: the
/// handler stores to a lock-free atomic and does nothing else. Call it only in commands that
/// poll the flag, or Ctrl-C would be ignored once.
void InstallInterruptHandler();

/// True when `flag` is given and set. Cheap enough to call in inner loops.
inline bool Interrupted(const std::atomic<bool>* flag) {
  return flag != nullptr && flag->load(std::memory_order_relaxed);
}

/// Thrown by work that has no meaningful partial result (a map build) when its interrupt flag
/// was set; always after its worker threads have stopped. `main` maps it to exit code 130.
class InterruptedError : public std::runtime_error {
 public:
  explicit InterruptedError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace ctamp
