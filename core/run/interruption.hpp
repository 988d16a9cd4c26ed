#pragma once
// Ctrl-C and SIGTERM as a request: while an InterruptionWatch lives, the first SIGINT or
// SIGTERM only sets a flag that the run reads between its steps (it then ends at the
// current time, its files whole, its summary "complete": false); a second one kills at once.
namespace millfire {

class InterruptionWatch {
 public:
  InterruptionWatch();   // installs the handlers
  ~InterruptionWatch();  // restores the ones before
  InterruptionWatch(const InterruptionWatch&) = delete;
  InterruptionWatch& operator=(const InterruptionWatch&) = delete;
};

// The signal that asked the run to stop (SIGINT or SIGTERM), 0 if none.
int interruption_signal();

// Thrown by a sweep (and so a calibration) that stopped on a signal between its runs.
struct Interrupted {
  int signal;
};

// "SIGINT" or "SIGTERM".
const char* signal_name(int signal);

}  // namespace millfire
