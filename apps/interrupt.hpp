// Ctrl-C for the long commands (`bfar odometry`, `bfar grid`): the first
// SIGINT (or SIGTERM) only sets a flag, which the command hands to the
// library as its cancellation check (eval::RunOptions::cancelled); the run
// stops at the next scan boundary and the command writes what it has. The
// handler resets itself (SA_RESETHAND), so a second Ctrl-C kills at once.
// Library code never installs handlers (docs/architecture.md, *Faults of long
// runs*).
//
//   InterruptGuard guard;                         // handlers installed
//   options.cancelled = [] { return interrupted(); };
//   ...; if (interrupted()) throw Interrupted("...");   // main exits 130
#pragma once

#include <csignal>
#include <stdexcept>
#include <string>

namespace bfar::cli {

/// Exit status of a command stopped by SIGINT (the shells' 128 + 2).
inline constexpr int kInterruptedStatus = 130;

/// Installs the handlers for its lifetime; restores the previous ones after.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

/// Whether SIGINT / SIGTERM arrived while a guard was installed (async-signal-safe read).
bool interrupted() noexcept;

/// Thrown by a command after it wrote the partial results; main prints
/// what() and exits with kInterruptedStatus.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace bfar::cli
