#include "framework/core/interruption.hpp"

#include <fmt/format.h>

#include <atomic>
#include <csignal>

namespace hpsim {

namespace {
std::atomic<int> pending_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler sets it");
}  // namespace

void request_interruption(int signal_number) {
  pending_signal.store(signal_number == 0 ? SIGINT : signal_number, std::memory_order_relaxed);
}

int interruption_signal() { return pending_signal.load(std::memory_order_relaxed); }

void clear_interruption() { pending_signal.store(0, std::memory_order_relaxed); }

void throw_if_interrupted(const std::string& where) {
  if (const int signal_number = interruption_signal()) {
    throw InterruptedError(fmt::format("interrupted by signal {} {}", signal_number, where));
  }
}

}  // namespace hpsim
