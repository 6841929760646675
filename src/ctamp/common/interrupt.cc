#include "ctamp/common/interrupt.h"

#include <signal.h>

namespace ctamp {
namespace {

static_assert(std::atomic<bool>::is_always_lock_free,
              "the SIGINT handler may only touch a lock-free atomic");

// Constant-initialised, so the handler never races a dynamic initialisation.
std::atomic<bool> g_interrupt{false};

extern "C" void OnInterrupt(int /*signal*/) { g_interrupt.store(true, std::memory_order_relaxed); }

}  // namespace

std::atomic<bool>& InterruptFlag() { return g_interrupt; }

void InstallInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  // SA_RESETHAND: the kernel restores SIG_DFL when the handler runs, so a second Ctrl-C
  // terminates the process. SA_RESTART: reads and writes in progress are not failed by it.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
}

}  // namespace ctamp
