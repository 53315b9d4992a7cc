// BalanceWindow (engine/parallel/balance_window.hpp): when a window closes, and what it offers the
// rebalancing.
#include <gtest/gtest.h>

#include "engine/parallel/balance_window.hpp"

namespace densa {
namespace {

using engine::BalanceWindow;

// Short evaluations: the window closes after kEvaluations of them, and each range's typical
// time is its median, so one evaluation in which a thread was held up does not count.
TEST(BalanceWindow, OneHeldUpEvaluationDoesNotMoveTheMedian) {
  BalanceWindow w;
  w.resize(2);
  std::size_t closed_after = 0;
  for (std::size_t e = 0; e < BalanceWindow::kEvaluations; ++e) {
    w.record(0, 1e-4 * (1.0 + 0.01 * static_cast<double>(e)));  // 100-119 us
    w.record(1, e == 7 ? 5e-3 : 2e-4);                          // one 5 ms hold-up
    if (w.close_evaluation()) {
      closed_after = e + 1;
      break;
    }
  }
  ASSERT_EQ(closed_after, BalanceWindow::kEvaluations);
  const std::vector<double>& typical = w.typical();
  ASSERT_EQ(typical.size(), 2u);
  EXPECT_DOUBLE_EQ(typical[0], 1e-4 * (1.0 + 0.01 * 9));  // the lower median of 100..119 us
  EXPECT_DOUBLE_EQ(typical[1], 2e-4);                     // the hold-up left out
  w.restart();
  EXPECT_EQ(w.evaluations(), 0u);
}

// Long evaluations (a large system): the window closes once its pair passes took kSeconds, so
// the shares follow the threads' speeds after a few evaluations, not after 20.
TEST(BalanceWindow, LongEvaluationsCloseTheWindowSooner) {
  BalanceWindow w;
  w.resize(2);
  const double each = 0.4 * BalanceWindow::kSeconds;  // the slower range's time
  w.record(0, each);
  w.record(1, 0.5 * each);
  EXPECT_FALSE(w.close_evaluation());
  w.record(0, 0.5 * each);
  w.record(1, each);
  EXPECT_FALSE(w.close_evaluation());  // 0.8 kSeconds
  w.record(0, each);
  w.record(1, 0.5 * each);
  EXPECT_TRUE(w.close_evaluation());  // 1.2 kSeconds
  EXPECT_EQ(w.evaluations(), 3u);
  EXPECT_DOUBLE_EQ(w.typical()[0], each);
  EXPECT_DOUBLE_EQ(w.typical()[1], 0.5 * each);
  // Of two evaluations, the shorter: a range held up in one of them is taken at its other.
  w.restart();
  w.record(0, 0.7 * BalanceWindow::kSeconds);  // held up
  w.record(1, 0.4 * BalanceWindow::kSeconds);
  EXPECT_FALSE(w.close_evaluation());
  w.record(0, 0.4 * BalanceWindow::kSeconds);
  w.record(1, 0.4 * BalanceWindow::kSeconds);
  EXPECT_TRUE(w.close_evaluation());  // 1.1 kSeconds
  EXPECT_DOUBLE_EQ(w.typical()[0], 0.4 * BalanceWindow::kSeconds);
  EXPECT_DOUBLE_EQ(w.typical()[1], 0.4 * BalanceWindow::kSeconds);
}

// A new range count starts an empty window; a range that recorded nothing reads 0 (which
// PairRanges::rebalance takes as "no measurement": the shares stay).
TEST(BalanceWindow, ANewRangeCountStartsOver) {
  BalanceWindow w;
  w.resize(2);
  w.record(0, 1e-3);
  w.record(1, 1e-3);
  EXPECT_FALSE(w.close_evaluation());
  w.resize(3);
  EXPECT_EQ(w.ranges(), 3u);
  EXPECT_EQ(w.evaluations(), 0u);
  w.record(0, 1e-3);
  w.record(2, 2e-3);
  EXPECT_FALSE(w.close_evaluation());
  const std::vector<double>& typical = w.typical();
  ASSERT_EQ(typical.size(), 3u);
  EXPECT_DOUBLE_EQ(typical[0], 1e-3);
  EXPECT_DOUBLE_EQ(typical[1], 0.0);
  EXPECT_DOUBLE_EQ(typical[2], 2e-3);
}

}  // namespace
}  // namespace densa
