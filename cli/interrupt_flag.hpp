// Ctrl-C for long loops (train, experiment): the first SIGINT only raises a
// flag that the loop checks between episodes, so the episode in flight ends
// and what was written so far stays consistent; a second Ctrl-C kills the
// process as usual.
#pragma once

#include <signal.h>

namespace agvsim::cli {

class InterruptFlag {
 public:
  // Installs the SIGINT handler; the destructor restores the previous one.
  InterruptFlag();
  ~InterruptFlag();
  InterruptFlag(const InterruptFlag&) = delete;
  InterruptFlag& operator=(const InterruptFlag&) = delete;

  bool raised() const;

 private:
  struct sigaction previous_ {};
};

// Exit code after a clean stop on Ctrl-C (the shell's 128 + SIGINT).
inline constexpr int kExitInterrupted = 130;

}  // namespace agvsim::cli
