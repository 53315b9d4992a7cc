// bench/full_model.toml (the config run_all.sh turns into checkpoints) is the physics of the
// built-in `densa bench full` case, and the contact case differs from it.
#include <gtest/gtest.h>

#include <string>

#include "app/bench_command.hpp"
#include "io/config.hpp"

namespace densa {
namespace {

TEST(BenchCases, FullModelConfigIsTheBuiltInFullCase) {
  const engine::Parameters file =
      io::load_config(std::string(DENSA_SOURCE_DIR) + "/bench/full_model.toml", {});
  const engine::Parameters full = app::bench_case_params("full", {});
  EXPECT_EQ(io::physics_hash(file), io::physics_hash(full));
  EXPECT_EQ(file.system.n, 1000);
  EXPECT_NE(io::physics_hash(app::bench_case_params("contact", {})), io::physics_hash(full));
  // At another N (run_all.sh's --set system.n=1000000) they still agree.
  EXPECT_EQ(io::physics_hash(io::load_config(
                std::string(DENSA_SOURCE_DIR) + "/bench/full_model.toml", {"system.n=1000000"})),
            io::physics_hash(app::bench_case_params("full", {"system.n=1000000"})));
}

}  // namespace
}  // namespace densa
