#include "interrupt_flag.hpp"

#include <atomic>
#include <csignal>

namespace agvsim::cli {
namespace {

// The one piece of process-wide mutable state: a signal handler can reach
// nothing else. Lock-free, so setting it is async-signal-safe.
std::atomic<bool> g_interrupted{false};  // NOLINT(cppcoreguidelines-avoid-non-const-global-variables)
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_sigint(int /*signal*/) { g_interrupted.store(true); }

}  // namespace

InterruptFlag::InterruptFlag() {
  g_interrupted.store(false);
  struct sigaction action{};
  action.sa_handler = on_sigint;
  sigemptyset(&action.sa_mask);
  // SA_RESETHAND: the second Ctrl-C gets the default action and ends the process.
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, &previous_);
}

InterruptFlag::~InterruptFlag() { sigaction(SIGINT, &previous_, nullptr); }

bool InterruptFlag::raised() const { return g_interrupted.load(); }

}  // namespace agvsim::cli
