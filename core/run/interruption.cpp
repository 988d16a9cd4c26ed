#include "run/interruption.hpp"

#include <unistd.h>

#include <csignal>

namespace millfire {
namespace {

volatile std::sig_atomic_t requested = 0;
struct sigaction before_int, before_term;

extern "C" void on_interruption(int signal) {
  requested = signal;
  constexpr char note[] = "\nmillfire: stopping at the end of the current step (signal again to kill)\n";
  const ssize_t written = write(STDERR_FILENO, note, sizeof note - 1);  // async-signal-safe
  (void)written;
}

}  // namespace

InterruptionWatch::InterruptionWatch() {
  requested = 0;
  struct sigaction action {};
  action.sa_handler = on_interruption;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // the second signal finds the default action: it kills
  sigaction(SIGINT, &action, &before_int);
  sigaction(SIGTERM, &action, &before_term);
}

InterruptionWatch::~InterruptionWatch() {
  sigaction(SIGINT, &before_int, nullptr);
  sigaction(SIGTERM, &before_term, nullptr);
}

int interruption_signal() { return requested; }

const char* signal_name(int signal) { return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal"; }

}  // namespace millfire
