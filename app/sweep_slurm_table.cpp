#include "app/sweep_slurm_table.hpp"

#include <fmt/format.h>

#include <cstdint>

#include "engine/errors.hpp"

namespace densa::app::sweep_file {

void read_slurm(const toml::table& t, const std::string& file, SlurmOptions& s) {
  for (const auto& [k, node] : t) {
    // A reference of its own: a lambda may not capture a structured binding (clang 14).
    const toml::node& v = node;
    const std::string name(k.str());
    const std::string where = at(file, v);
    auto text = [&]() {
      auto str = v.value_exact<std::string>();
      if (!str) throw InputError(fmt::format("{}: 'sweep.slurm.{}' must be a string", where, name));
      if (str->find('\n') != std::string::npos)
        throw InputError(fmt::format("{}: 'sweep.slurm.{}' must be one line", where, name));
      return *str;
    };
    auto count = [&](std::int64_t lo) {
      auto i = v.value_exact<std::int64_t>();
      if (!i || *i < lo || *i > 1'000'000)
        throw InputError(
            fmt::format("{}: 'sweep.slurm.{}' must be an integer >= {}", where, name, lo));
      return static_cast<int>(*i);
    };
    if (name == "partition") {
      s.partition = text();
    } else if (name == "time") {
      s.time = text();
    } else if (name == "account") {
      s.account = text();
    } else if (name == "job_name") {
      s.job_name = text();
    } else if (name == "signal_seconds") {
      s.signal_seconds = count(1);
    } else if (name == "max_parallel") {
      s.max_parallel = count(0);
    } else if (name == "extra") {
      const toml::array* a = v.as_array();
      if (!a)
        throw InputError(fmt::format(
            "{}: 'sweep.slurm.extra' must be an array of sbatch options, e.g. [\"--mem=2G\"]",
            where));
      for (const auto& e : *a) {
        auto str = e.value_exact<std::string>();
        if (!str || str->empty() || str->find('\n') != std::string::npos)
          throw InputError(fmt::format(
              "{}: 'sweep.slurm.extra' must hold one-line strings such as \"--mem=2G\"", where));
        s.extra.push_back(*str);
      }
    } else {
      throw InputError(fmt::format(
          "{}: unknown key 'sweep.slurm.{}' (known: partition, time, account, job_name, extra, "
          "signal_seconds, max_parallel)",
          where, name));
    }
  }
}

}  // namespace densa::app::sweep_file
