// SIGTERM and SIGINT ask `densa run` and `densa resume` to stop: the handler only records the
// signal, and the run loop looks at it after each batch of steps (at most about a quarter of a
// second of stepping), then writes a checkpoint, the summary (status "interrupted") and exits
// with code 4. A second signal while it does so changes nothing: the checkpoint is finished.
#pragma once

namespace densa::app {

// Catches SIGTERM and SIGINT while it lives; the earlier dispositions come back after.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

// The signal received since the program started (SIGTERM or SIGINT), or 0.
int stop_requested();

// "SIGTERM", "SIGINT", or "a signal" for any other.
const char* signal_name(int signal);

}  // namespace densa::app
