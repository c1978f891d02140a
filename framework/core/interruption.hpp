// Stopping long work from outside: SIGINT and SIGTERM set a flag that loading, assembly,
// simulation and batches poll, so every stage stops within about a second.
#pragma once

#include <stdexcept>
#include <string>

namespace hpsim {

// Work stopped from outside (SIGINT or SIGTERM); what() says where it stopped.
class InterruptedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Asks all running work to stop at its next check with an InterruptedError;
// async-signal-safe (a signal handler may call it). 0 means SIGINT.
void request_interruption(int signal_number);
// The signal that request_interruption() was called with, 0 if none.
int interruption_signal();
// Forgets a request (tests that interrupt on purpose).
void clear_interruption();
// Throws InterruptedError("interrupted by signal N <where>") when a stop was requested.
void throw_if_interrupted(const std::string& where);

}  // namespace hpsim
