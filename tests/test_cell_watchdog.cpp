// The matrix watchdog's policy (which deadline a cell gets, how the options are read) and the
// child process it runs cells in (requests and answers, kill, crash): harness/cell_watchdog.h and
// harness/child_process.h. The end-to-end run with a hanging cell is
// tests/matrix_watchdog_test.sh.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "common/input_error.h"
#include "common/stopwatch.h"
#include "harness/cell_watchdog.h"
#include "harness/child_process.h"

namespace gibench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(WatchdogOptions, AcceptsFactorsOffAndSeconds) {
  EXPECT_EQ(parse_watchdog_factor("10"), 10.0);
  EXPECT_EQ(parse_watchdog_factor("2.5"), 2.5);
  EXPECT_EQ(parse_watchdog_factor("0"), 0.0);
  EXPECT_EQ(parse_watchdog_factor("off"), 0.0);
  EXPECT_EQ(parse_watchdog_seconds("0.5"), 0.5);
  EXPECT_EQ(parse_watchdog_seconds("3600"), 3600.0);
}

TEST(WatchdogOptions, RefusesWhatIsNotAFactorOrSeconds) {
  for (const std::string bad : {"", "-1", "1", "1.9", "abc", "10x", "nan", "inf"}) {
    try {
      parse_watchdog_factor(bad);
      ADD_FAILURE() << "accepted --watchdog '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "--watchdog");
      EXPECT_NE(std::string(e.what()).find("expected a factor of at least 2"), std::string::npos);
    }
  }
  for (const std::string bad : {"", "0", "-3", "abc", "nan", "inf", "1e999"}) {
    try {
      parse_watchdog_seconds(bad);
      ADD_FAILURE() << "accepted --watchdog-seconds '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "--watchdog-seconds");
    }
  }
}

TEST(CellDeadline, IsTheFactorTimesATimeBudget) {
  const auto deadline = cell_deadline({10.0, {}}, Budget::of_seconds(3.0), std::nullopt);
  ASSERT_TRUE(deadline);
  EXPECT_DOUBLE_EQ(deadline->seconds, 30.0);
  EXPECT_EQ(deadline->rule, "10 × the 3s budget");
  EXPECT_EQ(watchdog_reason(*deadline, 31.04),
            "watchdog: killed after 31.0 s (10 × the 3s budget)");
}

TEST(CellDeadline, NeverComesBeforeTheMinimum) {
  const auto deadline = cell_deadline({10.0, {}}, Budget::of_seconds(0.05), std::nullopt);
  ASSERT_TRUE(deadline);
  EXPECT_DOUBLE_EQ(deadline->seconds, kWatchdogMinimumSeconds);
  EXPECT_NE(deadline->rule.find("raised to the 2 s minimum"), std::string::npos);
}

TEST(CellDeadline, EstimatesASampleBudgetFromFinishedCells) {
  EXPECT_FALSE(cell_deadline({10.0, {}}, Budget::of_samples(16), std::nullopt));
  const std::vector<json> finished = {
      {{"status", "ok"}, {"passes", 4}, {"prepare_seconds", 0.5}, {"render_seconds", 2.0}},
      {{"status", "ok"}, {"passes", 10}, {"prepare_seconds", 0.25}, {"render_seconds", 3.0}},
      {{"status", "failed"}, {"passes", 1}, {"prepare_seconds", 9.0}, {"render_seconds", 90.0}},
      {{"status", "not_applicable"}}};
  const std::optional<PassCost> cost = pass_cost_of(finished);
  ASSERT_TRUE(cost);
  // The costliest of the ok cells: 0.5 s per pass, 0.5 s to prepare.
  EXPECT_DOUBLE_EQ(cost->seconds_per_pass, 0.5);
  EXPECT_DOUBLE_EQ(cost->prepare_seconds, 0.5);
  const auto deadline = cell_deadline({10.0, {}}, Budget::of_samples(16), cost);
  ASSERT_TRUE(deadline);
  EXPECT_DOUBLE_EQ(deadline->seconds, 10.0 * (0.5 + 16 * 0.5));
  EXPECT_NE(deadline->rule.find("16spp"), std::string::npos);
  EXPECT_FALSE(pass_cost_of({{{"status", "ok"}, {"passes", 0}}}));
}

TEST(CellDeadline, TheCapBoundsEveryBudget) {
  const WatchdogPolicy capped{10.0, 5.0};
  EXPECT_DOUBLE_EQ(cell_deadline(capped, Budget::of_seconds(3.0), std::nullopt)->seconds, 5.0);
  EXPECT_DOUBLE_EQ(cell_deadline(capped, Budget::of_seconds(0.1), std::nullopt)->seconds, 2.0);
  const auto samples = cell_deadline(capped, Budget::of_samples(1 << 20), std::nullopt);
  ASSERT_TRUE(samples);
  EXPECT_DOUBLE_EQ(samples->seconds, 5.0);
  EXPECT_EQ(samples->rule, "the --watchdog-seconds 5 cap");
  // The cap alone, without a factor, is a watchdog too; a factor of 0 alone is not.
  const WatchdogPolicy cap_only{0.0, 0.5};
  EXPECT_TRUE(cap_only.enabled());
  EXPECT_DOUBLE_EQ(cell_deadline(cap_only, Budget::of_seconds(0.1), std::nullopt)->seconds, 0.5);
  EXPECT_FALSE((WatchdogPolicy{0.0, {}}).enabled());
}

class ChildProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    log_ = fs::temp_directory_path() /
           ("gibench_test_child_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log");
  }
  void TearDown() override { fs::remove(log_); }
  std::string log_text() const {
    std::ifstream in(log_);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  // The next event within `seconds`, which must be a line.
  static std::string next_line(ChildProcess& child, double seconds = 10.0) {
    const ChildProcess::Event event = child.next(seconds);
    EXPECT_EQ(event.kind, ChildProcess::Event::Kind::Line);
    return event.line;
  }
  fs::path log_;
};

// A shell that answers each line on descriptor 3 as the matrix's cell process does.
const std::string kEchoWorker =
    "while read -r line <&3; do echo \"started $line\" >&3; echo \"log $line\"; "
    "echo \"done $line\" >&3; done; echo bye";

TEST_F(ChildProcessTest, TakesRequestsAndAnswersOverDescriptor3) {
  ChildProcess child({"/bin/sh", "-c", kEchoWorker}, log_);
  for (const std::string request : {"0", "7", "12"}) {
    ASSERT_TRUE(child.send_line(request));
    EXPECT_EQ(next_line(child), "started " + request);
    EXPECT_EQ(next_line(child), "done " + request);
  }
  EXPECT_TRUE(child.running());
  // Nothing more comes until it is asked.
  EXPECT_EQ(child.next(0.05).kind, ChildProcess::Event::Kind::TimedOut);
  child.finish(5.0);
  EXPECT_FALSE(child.running());
  EXPECT_FALSE(child.exit_status().signaled);
  EXPECT_EQ(child.exit_status().exit_code, 0);
  EXPECT_EQ(log_text(), "log 0\nlog 7\nlog 12\nbye\n");
}

TEST_F(ChildProcessTest, ReportsTheExitCodeAfterTheLastLines) {
  ChildProcess child({"/bin/sh", "-c", "echo out; echo err >&2; echo last >&3; exit 3"}, log_);
  EXPECT_EQ(next_line(child), "last");
  EXPECT_EQ(child.next(10.0).kind, ChildProcess::Event::Kind::Ended);
  EXPECT_FALSE(child.exit_status().signaled);
  EXPECT_EQ(child.exit_status().exit_code, 3);
  EXPECT_EQ(log_text(), "out\nerr\n");
  // A request to a child that has ended fails, and does not end this process with SIGPIPE.
  EXPECT_FALSE(child.send_line("0"));
}

TEST_F(ChildProcessTest, ReportsTheSignalOfACrash) {
  ChildProcess child({"/bin/sh", "-c", "read -r line <&3; kill -SEGV $$"}, log_);
  ASSERT_TRUE(child.send_line("0"));
  EXPECT_EQ(child.next(10.0).kind, ChildProcess::Event::Kind::Ended);
  EXPECT_TRUE(child.exit_status().signaled);
  EXPECT_EQ(child.exit_status().signal, SIGSEGV);
  EXPECT_EQ(describe_signal(SIGSEGV), "SIGSEGV (Segmentation fault)");
}

TEST_F(ChildProcessTest, KillsTheWholeGroup) {
  // The shell's own child (sleep) is in the group too, and must go with it.
  const Stopwatch stopwatch;
  ChildProcess child({"/bin/sh", "-c", "sleep 30 & echo $! >&3; wait"}, log_);
  const std::string sleeper_text = next_line(child);
  EXPECT_EQ(child.next(0.3).kind, ChildProcess::Event::Kind::TimedOut);
  EXPECT_EQ(child.kill_group(1.0), SIGTERM);
  EXPECT_FALSE(child.running());
  EXPECT_LT(stopwatch.seconds(), 5.0);
  const pid_t sleeper = static_cast<pid_t>(std::stol(sleeper_text));
  // Killed by SIGTERM with the group; it is not our child, so it may linger a moment as a
  // zombie until init reaps it.
  bool gone = false;
  for (int i = 0; i < 200 && !gone; ++i) {
    std::ifstream stat("/proc/" + std::to_string(sleeper) + "/stat");
    std::string pid_text, name, state;
    gone = !(stat >> pid_text >> name >> state) || state == "Z";
    if (!gone) usleep(10000);
  }
  EXPECT_TRUE(gone) << "the group's other process outlived the kill";
}

TEST_F(ChildProcessTest, EscalatesToSigkillWhenSigtermIsIgnored) {
  const Stopwatch stopwatch;
  ChildProcess child({"/bin/sh", "-c", "trap '' TERM; echo ready >&3; while :; do :; done"}, log_);
  EXPECT_EQ(next_line(child), "ready");
  EXPECT_EQ(child.kill_group(0.3), SIGKILL);
  EXPECT_TRUE(child.exit_status().signaled);
  EXPECT_EQ(child.exit_status().signal, SIGKILL);
  EXPECT_LT(stopwatch.seconds(), 3.0);
}

TEST_F(ChildProcessTest, FinishKillsAChildThatDoesNotExitAtEndOfFile) {
  ChildProcess child({"/bin/sh", "-c", "echo ready >&3; while :; do :; done"}, log_);
  EXPECT_EQ(next_line(child), "ready");
  const Stopwatch stopwatch;
  child.finish(0.2);
  EXPECT_TRUE(child.exit_status().signaled);
  EXPECT_LT(stopwatch.seconds(), 3.0);
}

TEST_F(ChildProcessTest, AProgramThatCannotRunExits127) {
  ChildProcess child({"/no/such/program"}, log_);
  EXPECT_EQ(child.next(10.0).kind, ChildProcess::Event::Kind::Ended);
  EXPECT_EQ(child.exit_status().exit_code, 127);
  EXPECT_NE(log_text().find("cannot execute"), std::string::npos);
}

}  // namespace
}  // namespace gibench
