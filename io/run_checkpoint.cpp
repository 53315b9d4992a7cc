// A run directory's two checkpoints (io/checkpoint.hpp): the newest and the one before it, and
// the fallback from one to the other.
#include <fmt/format.h>

#include "engine/errors.hpp"
#include "io/checkpoint.hpp"

namespace densa::io {

std::filesystem::path checkpoint_file(const std::filesystem::path& dir) {
  return dir / "checkpoint.bin";
}
std::filesystem::path previous_checkpoint_file(const std::filesystem::path& dir) {
  return dir / "checkpoint.prev.bin";
}

LoadedCheckpoint read_run_checkpoint(const std::filesystem::path& dir, std::ostream& warn,
                                     bool& from_previous) {
  const std::filesystem::path newest = checkpoint_file(dir),
                              previous = previous_checkpoint_file(dir);
  from_previous = false;
  std::error_code ec;
  std::string newest_error;
  if (!std::filesystem::exists(newest, ec) && !std::filesystem::exists(previous, ec))
    throw InputError(
        fmt::format("cannot resume '{}': it holds no checkpoint ('{}'); `densa run CONFIG --out {} "
                    "--overwrite` starts the run again",
                    dir.string(), newest.string(), dir.string()));
  try {
    return read_checkpoint(newest);
  } catch (const InputError& e) {
    if (!std::filesystem::exists(previous, ec)) throw;
    newest_error = e.what();
  }
  try {
    LoadedCheckpoint ck = read_checkpoint(previous);
    warn << fmt::format(
        "densa: warning: {}; resuming from the checkpoint before it, '{}' (step {}, strain "
        "{:.6g})\n",
        newest_error, previous.string(), ck.sim->step_count(), ck.sim->strain());
    warn.flush();
    from_previous = true;
    return ck;
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}; and the checkpoint before it: {}", newest_error, e.what()));
  }
}

}  // namespace densa::io
