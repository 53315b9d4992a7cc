#include "app/sweep_stop_signals.hpp"

#include <signal.h>

#include <cstddef>

namespace densa::app {

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int s) { g_stop_signal = s; }

}  // namespace

SweepStopSignals::SweepStopSignals() {
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  for (std::size_t k = 0; k < 3; ++k) sigaction(kSignals[k], &sa, &old_[k]);
}

SweepStopSignals::~SweepStopSignals() {
  for (std::size_t k = 0; k < 3; ++k) sigaction(kSignals[k], &old_[k], nullptr);
}

int sweep_stop_signal() { return static_cast<int>(g_stop_signal); }

}  // namespace densa::app
