// A child's real-time priority: under SCHED_FIFO a child started with a raise runs that many priorities above
// the orchestrator, one started without inherits the orchestrator's, and the policy of a process that is gone
// reads "unknown". Needs the privilege of SCHED_FIFO (root or CAP_SYS_NICE); skipped without it.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "common/process.hpp"
#include "orchestrator/children.hpp"

using namespace neuroloco;

namespace {

// The child's policy once it has set it (between its fork and its exec), or the last read after 5 s.
std::string policy_when(pid_t pid, const std::string& expected) {
  std::string p;
  for (int i = 0; i < 500 && (p = scheduling_policy(pid)) != expected; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return p;
}

struct NormalSchedulingAtTheEnd {
  ~NormalSchedulingAtTheEnd() { reset_to_normal_scheduling(); }
};

}  // namespace

TEST(Children, UnderFifoAChildRunsItsRaiseAboveTheOrchestrator) {
  try {
    set_fifo_priority(10);
  } catch (const std::exception& e) {
    GTEST_SKIP() << e.what();
  }
  NormalSchedulingAtTheEnd normal;
  const std::string log = ::testing::TempDir() + "/neuroloco_children_test.log";
  std::vector<Child> children;
  children.push_back(spawn("raised", {"/bin/sleep", "30"}, log, {}, 3));
  children.push_back(spawn("flat", {"/bin/sleep", "30"}, log));
  children.push_back(spawn("capped", {"/bin/sleep", "30"}, log, {}, 200));
  EXPECT_EQ(policy_when(children[0].pid, "SCHED_FIFO 13"), "SCHED_FIFO 13");
  EXPECT_EQ(policy_when(children[1].pid, "SCHED_FIFO 10"), "SCHED_FIFO 10");
  EXPECT_EQ(policy_when(children[2].pid, "SCHED_FIFO 99"), "SCHED_FIFO 99");
  const pid_t gone = children[0].pid;
  stop_all(children, 2.0);
  EXPECT_EQ(scheduling_policy(gone), "unknown");
}

TEST(Children, WithoutFifoARaiseChangesNothing) {
  reset_to_normal_scheduling();
  std::vector<Child> children;
  children.push_back(spawn("raised", {"/bin/sleep", "30"}, ::testing::TempDir() + "/neuroloco_children_test.log", {}, 3));
  EXPECT_EQ(scheduling_policy(children[0].pid), "SCHED_OTHER");
  stop_all(children, 2.0);
}
