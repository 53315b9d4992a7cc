// bench/full_model.toml (the config run_all.sh turns into checkpoints) is the physics of the
// built-in `densa bench full` case, and the contact case differs from it. The ratios of
// `densa bench --rounds` are taken inside each round, against the right entries.
#include <gtest/gtest.h>

#include <string>
#include <vector>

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

// Two cases (N = 10^3 and 10^6, say), each with 1 thread pinned on CPU 0 and on CPU 1 and
// 2 threads on both, over two rounds in which the machine's speed changed.
TEST(BenchCases, RoundRatiosCompareEachRoundsOwnEntries) {
  using app::BenchEntry;
  const auto a = engine::PrefetchMode::automatic;
  const std::vector<BenchEntry> entries = {{0, 1, a, 0}, {0, 1, a, 1}, {0, 2, a, -1},
                                           {1, 1, a, 0}, {1, 1, a, 1}, {1, 2, a, -1}};
  const std::vector<std::vector<double>> speed = {{4.0, 6.0, 9.0, 3.0, 6.0, 8.0},
                                                  {8.0, 12.0, 18.0, 4.0, 12.0, 16.0}};
  const auto r = app::bench_ratios(entries, speed);
  ASSERT_EQ(r.size(), entries.size());
  for (std::size_t e = 0; e < 3; ++e) EXPECT_TRUE(r[e].to_first_case.empty()) << e;
  EXPECT_EQ(r[3].to_first_case, (std::vector<double>{0.75, 0.5}));  // against case 0 on CPU 0
  EXPECT_EQ(r[4].to_first_case, (std::vector<double>{1.0, 1.0}));   // ... on CPU 1
  EXPECT_EQ(r[5].to_first_case, (std::vector<double>{8.0 / 9.0, 16.0 / 18.0}));
  // 2 threads against the mean of the two pinned 1-thread speeds of the same case and round.
  EXPECT_EQ(r[2].to_one_thread, (std::vector<double>{1.8, 1.8}));
  EXPECT_EQ(r[5].to_one_thread, (std::vector<double>{8.0 / 4.5, 16.0 / 8.0}));
  for (std::size_t e : {0, 1, 3, 4}) EXPECT_TRUE(r[e].to_one_thread.empty()) << e;
  // Unpinned: the 1-thread entry with the same prefetch mode.
  const auto off = engine::PrefetchMode::off;
  const std::vector<BenchEntry> modes = {
      {0, 1, a, -1}, {0, 1, off, -1}, {0, 2, a, -1}, {0, 2, off, -1}};
  const auto m = app::bench_ratios(modes, {{5.0, 4.0, 9.0, 6.0}});
  EXPECT_EQ(m[2].to_one_thread, (std::vector<double>{1.8}));
  EXPECT_EQ(m[3].to_one_thread, (std::vector<double>{1.5}));
}

}  // namespace
}  // namespace densa
