#include "app/steady_report.hpp"

#include <fmt/format.h>

namespace densa::app {

std::string mark_undefined(std::string line) {
  for (const auto& [nan, na] : {std::pair{"-nan", " n/a"}, std::pair{"nan", "n/a"}})
    for (auto at = line.find(nan); at != std::string::npos; at = line.find(nan, at))
      line.replace(at, std::string(nan).size(), na);
  return line;
}

void print_steady_state(std::ostream& log, const nlohmann::json& summary) {
  const auto& st = summary.at("steady");
  if (!st.contains("eta_r")) return;
  const auto& window = st["eta_r"]["window"];
  if (window.is_null()) {
    log << "\nSteady state: no thermo row in the steady window\n";
  } else {
    log << fmt::format(
        "\nSteady state over {} [{:.4g}, {:.4g}] ({} rows; errors by blocking, see "
        "docs/model.md):\n",
        summary.at("config").at("shear").at("rate").get<double>() > 0.0 ? "strain" : "time",
        window[0].get<double>(), window[1].get<double>(),
        st["eta_r"]["samples"].get<std::int64_t>() + st["eta_r"]["undefined"].get<std::int64_t>());
    for (const char* q : {"eta_r", "eta_r_contact", "eta_r_hydro", "pressure", "mu", "J", "z",
                          "n_fc", "z_nonsliding", "theta_s"}) {
      const auto& e = st[q];
      std::string value = "n/a", note;
      if (!e["mean"].is_null()) {
        value = fmt::format("{:.5g} +- ", e["mean"].get<double>());
        if (e["err"].is_null()) {
          value += "n/a";
        } else {
          value += fmt::format("{:.2g}", e["err"].get<double>());
          note = e["plateau"].get<bool>()
                     ? fmt::format("({} independent blocks)", e["independent_blocks"].get<int>())
                     : std::string("(no plateau: a lower bound)");
        }
      }
      std::string line = fmt::format("  {:<14} = {:<22} {}", q, value, note);
      line.erase(line.find_last_not_of(' ') + 1);
      log << line << "\n";
    }
  }
  for (const auto& w : summary.value("warnings", nlohmann::json::array()))
    log << "Warning: " << w.get<std::string>() << "\n";
}

}  // namespace densa::app
