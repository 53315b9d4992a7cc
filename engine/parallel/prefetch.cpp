#include "engine/parallel/prefetch.hpp"

#include "engine/errors.hpp"

namespace densa::engine {

PrefetchMode prefetch_mode_from(const std::string& name) {
  if (name == "auto") return PrefetchMode::automatic;
  if (name == "on") return PrefetchMode::on;
  if (name == "off") return PrefetchMode::off;
  throw InputError("run.prefetch must be \"auto\", \"on\" or \"off\" (got \"" + name + "\")");
}

const char* prefetch_mode_name(PrefetchMode mode) {
  switch (mode) {
    case PrefetchMode::on:
      return "on";
    case PrefetchMode::off:
      return "off";
    case PrefetchMode::automatic:
      break;
  }
  return "auto";
}

}  // namespace densa::engine
