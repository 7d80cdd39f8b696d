#include "util/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>

namespace icvk {
namespace {

// Lock-free atomics are the C++17 way to share a flag with a signal handler (and, unlike a
// volatile sig_atomic_t, they may also be read from other threads).
std::atomic<int> g_interrupts{0};
static_assert(std::atomic<int>::is_always_lock_free);

constexpr char k_message[] =
    "\ninterrupted: finishing the current sample and writing the partial image (Ctrl-C again to quit)\n";

// Async-signal-safe only: atomics, write(2), _exit(2).
void on_sigint(int) {
  if (g_interrupts.fetch_add(1) > 0) _exit(130);
  const ssize_t ignored = ::write(STDERR_FILENO, k_message, sizeof k_message - 1);
  (void)ignored;
}

}  // namespace

// Installing again just re-registers the same handler (and the same flags).
void install_interrupt_handler() {
  struct sigaction action {};
  action.sa_handler = on_sigint;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: a Ctrl-C must not turn blocking calls elsewhere (file writes, waits) into EINTR
  // failures; the render notices the flag at its next poll.
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
}

bool interrupt_requested() { return g_interrupts.load() > 0; }

void clear_interrupt() { g_interrupts.store(0); }

}  // namespace icvk
