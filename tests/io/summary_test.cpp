// summary.json's steady state (io/summary.hpp) says what it has: every row of the window in
// the mean, the window actually used, null where there is no data, a warning saying why.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/summary.hpp"

namespace densa {
namespace {

// Rows at strain 0, 0.01, ..., with eta_r = f(k) and theta_s = g(k).
std::vector<engine::ThermoSample> rows(int n, double (*eta)(int), double (*theta)(int)) {
  std::vector<engine::ThermoSample> r(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    auto& s = r[static_cast<std::size_t>(k)];
    s.strain = 0.01 * k;
    s.time = 10.0 * k;
    s.eta_r = eta(k);
    s.theta_s = theta(k);
  }
  return r;
}

nlohmann::json summary(const engine::Parameters& p, const std::vector<engine::ThermoSample>& r) {
  return io::make_summary(p, r, engine::VelocityCorrelation(5.0, 10), io::RunTimings{},
                          "completed");
}

bool warns(const nlohmann::json& j, const std::string& text) {
  for (const auto& w : j.at("warnings"))
    if (w.get<std::string>().find(text) != std::string::npos) return true;
  return false;
}

TEST(Summary, SteadyMeanUsesEveryRowOfTheWindowAndReportsIt) {
  engine::Parameters p;
  p.analysis.steady_start = 0.2;
  // 13 rows in [0.2, 0.32]: the mean is over all 13 (13 % 8 would drop 5 of them).
  const auto r = rows(
      33, [](int k) { return 1.0 * k * k; }, [](int) { return 0.1; });
  const auto j = summary(p, r);
  const auto& e = j.at("steady").at("eta_r");
  double sum = 0.0;
  for (int k = 20; k <= 32; ++k) sum += k * k;
  EXPECT_DOUBLE_EQ(e.at("mean").get<double>(), sum / 13.0);
  EXPECT_EQ(e.at("samples").get<int>(), 13);
  EXPECT_DOUBLE_EQ(e.at("window")[0].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(e.at("window")[1].get<double>(), 0.32);
}

TEST(Summary, WindowIsTheStrainsOfTheRowsUsed) {
  engine::Parameters p;
  p.analysis.steady_start = 0.105;  // between two rows: the first row used is at 0.11
  const auto j = summary(p, rows(
                                21, [](int k) { return 1.0 * k; }, [](int) { return 0.1; }));
  EXPECT_DOUBLE_EQ(j["steady"]["eta_r"]["window"][0].get<double>(), 0.11);
  EXPECT_DOUBLE_EQ(j["steady"]["eta_r"]["window"][1].get<double>(), 0.2);
}

TEST(Summary, EmptyWindowIsNullWithAWarning) {
  engine::Parameters p;
  p.analysis.steady_start = 1.5;  // a run that ended at strain 0.01
  const auto j = summary(p, rows(
                                2, [](int) { return 7.0; }, [](int) { return 0.1; }));
  for (const auto& [name, e] : j.at("steady").items()) {
    EXPECT_TRUE(e.at("mean").is_null()) << name;
    EXPECT_TRUE(e.at("err").is_null()) << name;
    EXPECT_TRUE(e.at("window").is_null()) << name;
    EXPECT_EQ(e.at("samples").get<int>(), 0) << name;
  }
  EXPECT_TRUE(warns(j, "no thermo row in the steady window")) << j["warnings"];
  // No c(r) sample: no file, no length.
  EXPECT_TRUE(j["velocity_correlation"]["file"].is_null());
  EXPECT_TRUE(j["velocity_correlation"]["xi"].is_null());
  EXPECT_TRUE(warns(j, "velocity_correlation.csv is not written")) << j["warnings"];
}

TEST(Summary, TooFewRowsForTheBlocksGiveNoErrorBar) {
  engine::Parameters p;
  p.analysis.steady_start = 0.0;
  p.analysis.blocks = 8;
  const auto j = summary(p, rows(
                                5, [](int k) { return 1.0 + k; }, [](int) { return 0.1; }));
  const auto& e = j["steady"]["eta_r"];
  EXPECT_DOUBLE_EQ(e["mean"].get<double>(), 3.0);
  EXPECT_TRUE(e["err"].is_null());
  EXPECT_FALSE(e["plateau"].get<bool>());
  EXPECT_TRUE(warns(j, "fewer than analysis.blocks = 8")) << j["warnings"];
  // One row (a run to strain 0): a value, no error bar.
  const auto one = summary(p, rows(
                                  1, [](int) { return 4.0; }, [](int) { return 0.1; }));
  EXPECT_DOUBLE_EQ(one["steady"]["eta_r"]["mean"].get<double>(), 4.0);
  EXPECT_TRUE(one["steady"]["eta_r"]["err"].is_null());
  EXPECT_TRUE(one["steady"]["eta_r"]["err_naive"].is_null());
}

TEST(Summary, UndefinedRowsAreLeftOutOfTheAverageAndCounted) {
  engine::Parameters p;
  p.analysis.steady_start = 0.0;
  // theta_s undefined (P <= 0) in every third row.
  const auto j = summary(
      p, rows(
             30, [](int) { return 2.0; },
             [](int k) { return k % 3 == 0 ? std::numeric_limits<double>::quiet_NaN() : 0.5; }));
  const auto& e = j["steady"]["theta_s"];
  EXPECT_DOUBLE_EQ(e["mean"].get<double>(), 0.5);
  EXPECT_EQ(e["samples"].get<int>(), 20);
  EXPECT_EQ(e["undefined"].get<int>(), 10);
  EXPECT_TRUE(warns(j, "theta_s (10 of 30)")) << j["warnings"];
}

TEST(Summary, SteadyEntriesCarryTheBlockingAnalysis) {
  engine::Parameters p;
  p.analysis.steady_start = 0.0;
  const auto j =
      summary(p, rows(
                     512, [](int k) { return std::sin(1.7 * k) * 3.0; }, [](int) { return 0.1; }));
  const auto& e = j["steady"]["eta_r"];
  for (const char* key : {"mean", "err", "err_naive", "plateau", "level", "blocks",
                          "independent_blocks", "samples", "undefined", "window"})
    EXPECT_TRUE(e.contains(key)) << key;
  EXPECT_TRUE(e["plateau"].get<bool>());
  EXPECT_EQ(e["independent_blocks"], e["blocks"]);
  EXPECT_GE(e["blocks"].get<int>(), 8);
}

TEST(Summary, ATimeWindowWhenTheShearRateIsZero) {
  engine::Parameters p;
  p.shear.rate = 0.0;  // strains stay 0; the window is in time
  p.analysis.steady_start = 100.0;
  const auto j = summary(p, rows(
                                21, [](int) { return 1.0; }, [](int) { return 0.1; }));
  EXPECT_EQ(j["steady"]["theta_s"]["samples"].get<int>(), 11);  // times 100 ... 200
  EXPECT_DOUBLE_EQ(j["steady"]["theta_s"]["window"][0].get<double>(), 100.0);
}

}  // namespace
}  // namespace densa
