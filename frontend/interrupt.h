#pragma once
// SIGINT or SIGTERM stops a run after the current step, so that the temporary files are removed
// and earlier outputs stay as they were. The handler is reset when it runs: a second signal takes
// the default action at once, for a run that does not stop quickly enough.

#include <signal.h>

#include <csignal>

namespace backsub::cli {

// Nonzero once a signal arrived while an InterruptGuard was in place.
extern volatile std::sig_atomic_t gInterrupted;

class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction previousInt_ {};
  struct sigaction previousTerm_ {};
};

}  // namespace backsub::cli
