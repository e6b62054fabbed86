// The progress meter (harness/progress_meter.h): plain lines off a terminal, one rewritten bar
// line on one, nothing when disabled.
#include "harness/progress_meter.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "common/counted.h"

namespace gibench {
namespace {

// What a meter wrote into a temporary file.
class MeterOutput {
 public:
  MeterOutput() : file_(std::tmpfile()) {}
  ~MeterOutput() {
    if (file_) std::fclose(file_);
  }
  std::FILE* file() const { return file_; }
  std::string text() const {
    std::fflush(file_);
    std::rewind(file_);
    std::string out;
    for (int c = std::fgetc(file_); c != EOF; c = std::fgetc(file_)) out += static_cast<char>(c);
    return out;
  }

 private:
  std::FILE* file_;
};

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(ProgressMeter, PlainLinesComeAtEveryTenth) {
  MeterOutput out;
  {
    ProgressMeter meter("box", "pass", "passes", out.file(), false, true);
    meter.begin_phase("prepare");
    meter.end_phase(2.0);
    for (uint64_t done = 1; done <= 1000; ++done)
      meter.update(static_cast<double>(done) / 1000.0, done, 0.01 * done, 0.01 * done + 2.0);
    meter.finish(1000, 10.0, 12.0);
  }
  const std::string text = out.text();
  // prepare's two lines, the first update, one per tenth from 10% to 90%, the last line
  EXPECT_EQ(count(text, "\n"), 2u + 1u + 9u + 1u) << text;
  EXPECT_NE(text.find("box: prepare ...\n"), std::string::npos) << text;
  EXPECT_NE(text.find("box: prepare took 2s\n"), std::string::npos) << text;
  EXPECT_NE(text.find("box: 50% (500 passes, 100 passes/s, ETA "), std::string::npos) << text;
  EXPECT_NE(text.find("box: done, 1000 passes in 12s, 100 passes/s\n"), std::string::npos) << text;
  EXPECT_NE(text.find("box: 0% (1 pass, 100 passes/s, ETA "), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos) << "no terminal control in a log";
}

TEST(ProgressMeter, TerminalBarIsRewrittenInPlace) {
  MeterOutput out;
  {
    ProgressMeter meter("box", "pass", "passes", out.file(), true, true);
    meter.update(0.25, 250, 2.5, 2.5, "now this");
    meter.update(0.5, 500, 5.0, 5.0);  // within the redraw interval: not drawn
  }
  const std::string text = out.text();
  EXPECT_NE(text.find("\r\033[Kbox [#####...............]  25%  250 passes, 100 passes/s, "
                      "ETA 8s; now this"),
            std::string::npos)
      << text;
  EXPECT_EQ(count(text, "\r\033[K"), 1u) << text;
  EXPECT_EQ(text.back(), '\n') << "the destructor ends an open bar line";
}

TEST(ProgressMeter, DisabledWritesNothing) {
  MeterOutput out;
  {
    ProgressMeter meter("box", "pass", "passes", out.file(), false, false);
    meter.begin_phase("prepare");
    meter.update(0.5, 5, 1.0, 1.0);
    meter.finish(10, 2.0, 2.0);
  }
  EXPECT_EQ(out.text(), "");
}

TEST(ProgressMeter, DurationsRead) {
  EXPECT_EQ(format_duration(4.4), "4s");
  EXPECT_EQ(format_duration(125.0), "2m05s");
  EXPECT_EQ(format_duration(4020.0), "1h07m");
  EXPECT_EQ(format_duration(-1.0), "?");
}

TEST(Counted, NounsTakeThePluralExceptForOne) {
  EXPECT_EQ(counted(1, "sample"), "1 sample");
  EXPECT_EQ(counted(2, "sample"), "2 samples");
  EXPECT_EQ(counted(0, "pass", "passes"), "0 passes");
  EXPECT_EQ(counted_unit(1, "sample per pixel"), "1 sample per pixel");
  EXPECT_EQ(counted_unit(64, "sample per pixel"), "64 samples per pixel");
  EXPECT_EQ(counted_unit(3, "pass (visible points and a photon pass)"),
            "3 passes (visible points and a photon pass)");
  EXPECT_EQ(counted_unit(6, "mutation per pixel"), "6 mutations per pixel");
  EXPECT_EQ(counted_unit(2, "iteration"), "2 iterations");
}

}  // namespace
}  // namespace gibench
