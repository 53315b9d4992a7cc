// What `densa run` shows and keeps (README "Running", "Output"): a step column in thermo.csv
// and on the console; DIR/log.txt, a copy of what the console printed; a progress line updated
// in place on a terminal and plain progress lines otherwise; --version; and README synopses
// that list every option each subcommand has.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::read_file;
using testing_support::run_densa;

// 200 spheres, 500 steps per 0.001 of strain (dt = 2e-3, rate 1e-3).
fs::path config(const fs::path& dir, double strain) {
  const fs::path f = dir / "c.toml";
  std::ofstream(f) << "[system]\nn = 200\nphi = 0.5\n[shear]\nstrain = " << strain
                   << "\n[output]\nthermo_every = 0.001\ncheckpoint_every = 0\n";
  return f;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

// What densa itself printed: without the banner an OpenMP tool writes to stderr of its own
// (LLVM Archer's, under the ThreadSanitizer stage of .ci/run), which log.txt cannot hold.
std::string densa_printed(const std::string& output) {
  std::string out;
  for (const auto& l : lines_of(output))
    if (l.rfind("Archer detected OpenMP application", 0) != 0) out += l + "\n";
  return out;
}

TEST(Console, ThermoCsvAndTheConsoleHaveAStepColumn) {
  testing_support::ScratchDir scratch("densa_console_");
  const fs::path out = scratch.path / "out";
  const auto r = run_densa("run " + config(scratch.path, 0.003).string() + " --out " +
                           out.string() + " --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = lines_of(read_file(out / "thermo.csv"));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].rfind("step,strain,time,", 0), 0u) << rows[0];
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const std::string step = rows[k].substr(0, rows[k].find(','));
    const double strain = std::stod(rows[k].substr(step.size() + 1));
    EXPECT_EQ(step, std::to_string(500 * (k - 1))) << rows[k];
    EXPECT_NEAR(strain, 0.001 * static_cast<double>(k - 1), 1e-12) << rows[k];
  }
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\n +step +strain +eta_r)"))) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\n +1500 +0\.0030 )"))) << r.output;
  // The timing table says what its Integ row holds.
  EXPECT_NE(r.output.find("Integ: the drift of each batch's first step only"), std::string::npos)
      << r.output;
}

TEST(Console, LogTxtHoldsWhatTheConsolePrintedAndAResumeAddsToIt) {
  testing_support::ScratchDir scratch("densa_console_");
  const fs::path out = scratch.path / "out";
  const auto run = run_densa("run " + config(scratch.path, 0.002).string() + " --out " +
                             out.string() + " --threads 1");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_EQ(read_file(out / "log.txt"), densa_printed(run.output));
  const auto resume = run_densa("resume " + out.string() + " --strain 0.003 --threads 1");
  ASSERT_EQ(resume.code, 0) << resume.output;
  EXPECT_EQ(read_file(out / "log.txt"), densa_printed(run.output + resume.output));
  EXPECT_NE(resume.output.find("resumed at step 1000"), std::string::npos) << resume.output;
}

TEST(Console, AProgressLineIsUpdatedInPlaceOnATerminalAndKeptOutOfTheLog) {
  testing_support::ScratchDir scratch("densa_console_");
  const fs::path out = scratch.path / "out";
  const auto r = testing_support::run_densa_on_a_terminal(
      {"run", config(scratch.path, 0.05).string(), "--out", out.string(), "--threads", "1"});
  ASSERT_EQ(r.code, 0) << r.output;
  // 25000 steps of 200 spheres: seconds even on a fast node, against the line's 0.25 s update.
  // "\rstep N/25000 (P %)  strain S/0.05  R steps/s  ETA H:MM:SS", then cleared to the end of
  // the line.
  const std::regex progress(
      R"(\rstep [0-9]+/25000 \([0-9.]+ %\)  strain [0-9.e-]+/0\.05  [0-9.e+]+ steps/s  ETA [0-9]+:[0-9]{2}:[0-9]{2}\x1b\[K)");
  EXPECT_TRUE(std::regex_search(r.output, progress)) << r.output;
  const std::string log = read_file(out / "log.txt");
  EXPECT_EQ(log.find("ETA"), std::string::npos) << log;
  EXPECT_EQ(log.find('\r'), std::string::npos) << log;
  EXPECT_EQ(log.find("\x1b["), std::string::npos) << log;
}

TEST(Console, PlainProgressLinesWhenNotOnATerminal) {
  testing_support::ScratchDir scratch("densa_console_");
  const fs::path out = scratch.path / "out";
  const auto r = run_densa("run " + config(scratch.path, 0.01).string() + " --out " + out.string() +
                           " --threads 1 --set output.progress_seconds=0.05");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::regex_search(
      r.output, std::regex(R"(\nprogress: step [0-9]+/5000 .* steps/s  ETA [0-9]+:[0-9]{2})")))
      << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos);
  // Off: none.
  const auto quiet =
      run_densa("run " + config(scratch.path, 0.01).string() + " --out " +
                (scratch.path / "quiet").string() + " --threads 1 --set output.progress_seconds=0");
  ASSERT_EQ(quiet.code, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("progress:"), std::string::npos) << quiet.output;
}

TEST(Console, VersionIsPrintedAndRecordedInTheSummaryAndTheLog) {
  const auto v = run_densa("--version");
  ASSERT_EQ(v.code, 0) << v.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_match(v.output, m, std::regex(R"(densa ([0-9]+\.[0-9]+\.[0-9]+)\n)")))
      << v.output;
  const std::string version = m[1];
  testing_support::ScratchDir scratch("densa_console_");
  const fs::path out = scratch.path / "out";
  ASSERT_EQ(run_densa("run " + config(scratch.path, 0.001).string() + " --out " + out.string() +
                      " --threads 1")
                .code,
            0);
  const auto summary = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(summary.at("version"), version);
  EXPECT_EQ(read_file(out / "log.txt").rfind("densa " + version + ": ", 0), 0u);
}

// The options of `densa SUB --help` (CLI11's list: lines "  --name ..." or "  -x,--name ...").
std::set<std::string> help_options(const std::string& sub) {
  const auto r = run_densa(sub + " --help");
  EXPECT_EQ(r.code, 0) << r.output;
  std::set<std::string> names;
  const std::regex option(R"(^\s+(-\w,)?(--[\w-]+))");
  for (const auto& line : lines_of(r.output)) {
    std::smatch m;
    if (std::regex_search(line, m, option) && m[2] != "--help") names.insert(m[2]);
  }
  return names;
}

// The README's synopsis line "densa SUB ...".
std::string synopsis(const std::string& sub) {
  for (const auto& line : lines_of(read_file(fs::path(DENSA_SOURCE_DIR) / "README.md")))
    if (line.rfind("densa " + sub + " ", 0) == 0) return line;
  return "";
}

TEST(Console, TheReadmeSynopsesListEveryOptionOfEachSubcommand) {
  for (const std::string sub : {"run", "resume", "render", "analyze", "bench"}) {
    const std::string line = synopsis(sub);
    ASSERT_FALSE(line.empty()) << "no synopsis of densa " << sub << " in README.md";
    const auto names = help_options(sub);
    EXPECT_FALSE(names.empty()) << sub;
    for (const auto& name : names)
      EXPECT_TRUE(std::regex_search(line, std::regex("[\\[ |]" + name + "[\\] =]")))
          << "README's synopsis of densa " << sub << " lacks " << name << ": " << line;
  }
}

// `bench --per-cpu`: its ratio is to the mean of the pinned 1-thread entries
// (app/bench_summary.hpp, bench_ratios), in the help and in the README alike.
TEST(Console, BenchPerCpuHelpAndReadmeSayTheRatioIsToTheMean) {
  const auto help = run_densa("bench --help");
  const auto at = help.output.find("--per-cpu");
  ASSERT_NE(at, std::string::npos) << help.output;
  const std::string text = help.output.substr(at, help.output.find("--per-thread") - at);
  EXPECT_NE(text.find("to the mean of those"), std::string::npos) << text;
  EXPECT_EQ(text.find("their sum"), std::string::npos) << text;
  EXPECT_NE(
      read_file(fs::path(DENSA_SOURCE_DIR) / "README.md").find("to the mean of the pinned CPUs"),
      std::string::npos);
}

}  // namespace
}  // namespace densa
