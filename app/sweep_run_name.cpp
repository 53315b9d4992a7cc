#include "app/sweep_run_name.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace densa::app {

std::string key_label(const std::string& key) {
  static const std::map<std::string, std::string> short_names = {
      {"system.phi", "phi"},          {"active.force", "fa"},          {"active.fraction", "ca"},
      {"active.persistence", "tau"},  {"contact.friction", "mu"},      {"fluid.viscosity", "eta"},
      {"lubrication.enabled", "lub"}, {"active.start_strain", "start"}};
  if (auto it = short_names.find(key); it != short_names.end()) return it->second;
  const auto dot = key.find('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string safe_name(const std::string& s) {
  std::string out;
  for (const char c : s)
    out +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+') ? c : '_';
  return out;
}

std::string number_label(double v) { return fmt::format("{:.6g}", v); }

std::map<std::string, std::string> varied_labels(const std::vector<std::string>& varied_keys) {
  std::map<std::string, std::string> labels;
  for (const auto& k : varied_keys) {
    const std::string l = key_label(k);
    const bool shared = std::count_if(varied_keys.begin(), varied_keys.end(),
                                      [&](const std::string& o) { return key_label(o) == l; }) > 1;
    labels[k] = shared ? safe_name(k) : l;
  }
  return labels;
}

std::string run_dir_name(const std::vector<SweepValue>& values,
                         const std::map<std::string, std::string>& labels, std::int64_t seed,
                         bool seed_varied) {
  std::string name;
  for (const auto& v : values) {
    if (!name.empty()) name += '_';
    name += labels.at(v.key) + v.label;
  }
  if (!seed_varied) name += fmt::format("{}s{}", name.empty() ? "" : "_", seed);
  return name;
}

}  // namespace densa::app
