// Cooperative Ctrl-C (SIGINT) and SIGTERM handling. The first signal only sets a flag, so a long
// command (plan, evaluate) can stop at its next check point, leave no half-written output (outputs
// go through writeFileAtomic) and exit with 130; a second signal exits at once with 130, for a user
// who does not want to wait for the next check point.
#pragma once
#include "poegrasp/core/error.hpp"

namespace poegrasp {

/// Thrown by interrupt::throwIfRequested(); the apps catch it and exit with 130 (128 + SIGINT).
class POEGRASP_CORE_API Interrupted : public Error {
 public:
  Interrupted() : Error("interrupted") {}
  using Error::Error;
  ~Interrupted() override;  // in interrupt.cpp: the vtable lives in the core library (error.hpp)
};

namespace interrupt {

/// Installs the SIGINT and SIGTERM handlers (idempotent; call once from main()).
void install();

/// True once a SIGINT or SIGTERM arrived after install(), or request() was called.
/// Async-signal-safe and cheap (one relaxed atomic load): poll it in loops.
bool requested();

/// Throws poegrasp::Interrupted if requested(); call it between stages and in long loops.
void throwIfRequested();

/// Sets the flag as a signal would (for tests and for code that wants to stop a run itself).
void request();

/// Clears the flag (tests only: a real run stops after the first request).
void reset();

}  // namespace interrupt
}  // namespace poegrasp
