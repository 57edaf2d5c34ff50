// The host's CPU times from /proc/stat: which columns are busy, idle and steal, a line that is not the totals,
// and the live file of this machine.
#include <gtest/gtest.h>

#include "common/process.hpp"

namespace neuroloco {
namespace {

TEST(CpuTimes, ParsesTheTotalsLineIntoBusyIdleAndSteal) {
  // user nice system idle iowait irq softirq steal guest guest_nice
  const CpuTimes c = parse_cpu_times("cpu  100 2 30 400 5 6 7 80 0 0\ncpu0 50 1 15 200 2 3 3 40 0 0\n");
  ASSERT_TRUE(c.ok);
  EXPECT_EQ(c.busy, 100u + 2 + 30 + 6 + 7);
  EXPECT_EQ(c.idle, 400u + 5);
  EXPECT_EQ(c.steal, 80u);
  EXPECT_EQ(c.total(), 145u + 405 + 80);
}

TEST(CpuTimes, RefusesALineThatIsNotTheTotals) {
  EXPECT_FALSE(parse_cpu_times("cpu0 1 2 3 4 5 6 7 8\n").ok);
  EXPECT_FALSE(parse_cpu_times("cpu 1 2 3\n").ok);
  EXPECT_FALSE(parse_cpu_times("").ok);
}

TEST(CpuTimes, ThisHostsTimesGrow) {
  const CpuTimes a = read_cpu_times();
  ASSERT_TRUE(a.ok) << "/proc/stat";
  volatile double x = 0;
  for (int i = 0; i < 20000000; ++i) x = x + 1e-9 * i;  // some work, so that time passes
  const CpuTimes b = read_cpu_times();
  ASSERT_TRUE(b.ok);
  EXPECT_GE(b.total(), a.total());
  EXPECT_GE(b.busy, a.busy);
  EXPECT_GE(b.steal, a.steal);
}

}  // namespace
}  // namespace neuroloco
