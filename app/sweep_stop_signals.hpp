// SIGINT, SIGTERM and SIGHUP ask `densa sweep` and `densa sweep-task` to stop: the handler only
// records the signal; the sweep passes one SIGTERM on to each of its runs (each writes its
// checkpoint and exits 4) and waits for them.
#pragma once

#include <csignal>

namespace densa::app {

// Catches SIGINT, SIGTERM and SIGHUP while it lives (without SA_RESTART, so that a sleep or wait
// returns at once); the earlier dispositions come back after.
class SweepStopSignals {
 public:
  SweepStopSignals();
  ~SweepStopSignals();
  SweepStopSignals(const SweepStopSignals&) = delete;
  SweepStopSignals& operator=(const SweepStopSignals&) = delete;

 private:
  static constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction old_[3]{};
};

// The signal received since the newest SweepStopSignals was made, or 0.
int sweep_stop_signal();

}  // namespace densa::app
