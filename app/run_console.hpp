// The console account of `densa run` and `densa resume` (app/run_log.hpp): the thermo table, a
// row per thermo sample ("n/a" where a value is undefined), and the end-of-run summary: loop
// time, speed, thread balance and waits, the per-kernel split of the time and the steady state
// (app/steady_report.hpp).
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

#include "engine/observables/thermo.hpp"
#include "io/summary.hpp"

namespace densa::app {

void print_thermo_header(std::ostream& log);
void print_thermo(std::ostream& log, const engine::ThermoSample& s);
void print_end_summary(std::ostream& log, const io::RunTimings& t, const nlohmann::json& summary);

}  // namespace densa::app
