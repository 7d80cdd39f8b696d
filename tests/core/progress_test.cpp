// Progress reporting (src/util/progress.h) and Ctrl-C handling (src/util/interrupt.h). Progress is
// tested through its real output: stderr (fd 2) is redirected to a file while it runs, with the
// mode forced by ICVK_PROGRESS.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "util/interrupt.h"
#include "util/progress.h"

namespace {

// Sends fd 2 to a temporary file until text() is called.
class StderrCapture {
 public:
  StderrCapture() {
    path_ = std::filesystem::temp_directory_path() / ("icvk-stderr-" + std::to_string(::getpid()));
    std::fflush(stderr);
    saved_ = ::dup(STDERR_FILENO);
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  ~StderrCapture() {
    restore();
    std::filesystem::remove(path_);
  }

  std::string text() {
    restore();
    std::ifstream in(path_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
    saved_ = -1;
  }

  std::filesystem::path path_;
  int saved_ = -1;
};

// Sets ICVK_PROGRESS for one test and restores it.
class ProgressOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* v = std::getenv("ICVK_PROGRESS");
    saved_ = v ? std::optional<std::string>(v) : std::nullopt;
  }
  void TearDown() override {
    if (saved_) setenv("ICVK_PROGRESS", saved_->c_str(), 1);
    else unsetenv("ICVK_PROGRESS");
  }
  static void mode(const char* m) { setenv("ICVK_PROGRESS", m, 1); }

 private:
  std::optional<std::string> saved_;
};

size_t count(const std::string& text, char c) { return static_cast<size_t>(std::count(text.begin(), text.end(), c)); }

TEST_F(ProgressOutput, PlainModePrintsOneLineAtOnceThenTheFinalOne) {
  mode("plain");
  StderrCapture capture;
  {
    icvk::Progress progress("render", 128, "spp", false);
    progress.update(48, "3.1 Mrays/s");
    progress.update(64, "3.2 Mrays/s");  // within 5 s of the first: not printed
    progress.update(128, "3.3 Mrays/s");
    progress.finish();
  }
  const std::string out = capture.text();
  const std::string first = out.substr(0, out.find('\n'));
  EXPECT_EQ(first.rfind("render  48/128 spp (37%)  3.1 Mrays/s  ETA 0:", 0), 0u) << out;
  EXPECT_EQ(out.find("64/128"), std::string::npos) << out;
  const std::string last = out.substr(first.size() + 1);
  EXPECT_EQ(last.rfind("render 128/128 spp  3.3 Mrays/s  done in 0:0", 0), 0u) << out;
  EXPECT_EQ(count(out, '\n'), 2u) << out;
  EXPECT_EQ(out.back(), '\n');
  EXPECT_EQ(count(out, '\r'), 0u) << out;
}

TEST_F(ProgressOutput, UnfinishedWorkSaysStoppedAndDestructorFinishes) {
  mode("plain");
  StderrCapture capture;
  {
    icvk::Progress progress("build", 10, "records", false);
    progress.update(0);
    progress.update(3);
  }
  const std::string out = capture.text();
  EXPECT_NE(out.find("build  0/10 records (0%)  ETA --:--\n"), std::string::npos) << out;
  EXPECT_NE(out.find("build  3/10 records  stopped after 0:0"), std::string::npos) << out;
  EXPECT_EQ(count(out, '\n'), 2u) << out;
}

TEST_F(ProgressOutput, TerminalModeRedrawsOneLineWithABar) {
  mode("tty");
  StderrCapture capture;
  {
    icvk::Progress progress("render", 128, "spp", false);
    progress.update(48, "3.1 Mrays/s");
    progress.finish();
    progress.finish();  // idempotent
  }
  const std::string out = capture.text();
  // 48/128 of a 20-character bar is 7 characters.
  EXPECT_EQ(out.rfind("\rrender [#######-------------]  48/128 spp  3.1 Mrays/s  ETA 0:", 0), 0u) << out;
  EXPECT_NE(out.find("\rrender [#######-------------]  48/128 spp  3.1 Mrays/s  stopped after 0:0"),
            std::string::npos)
      << out;
  EXPECT_EQ(count(out, '\n'), 1u) << out;
  EXPECT_EQ(out.back(), '\n');
}

TEST_F(ProgressOutput, QuietAndOffPrintNothing) {
  mode("plain");
  StderrCapture capture;
  {
    icvk::Progress progress("render", 4, "spp", true);
    progress.update(1, "x");
    progress.finish();
  }
  mode("off");
  {
    icvk::Progress progress("render", 4, "spp", false);
    progress.update(4, "x");
  }
  EXPECT_EQ(capture.text(), "");
}

TEST_F(ProgressOutput, ZeroTotalIsRejected) {
  EXPECT_THROW(icvk::Progress("render", 0, "spp", true), std::invalid_argument);
}

// Leaves SIGINT at its default action after each test, so a real Ctrl-C ends the test run.
class Interrupt : public ::testing::Test {
 protected:
  void SetUp() override { icvk::clear_interrupt(); }
  void TearDown() override {
    std::signal(SIGINT, SIG_DFL);
    icvk::clear_interrupt();
  }
};

TEST_F(Interrupt, FirstSigintSetsTheFlagAndKeepsRunning) {
  icvk::install_interrupt_handler();
  icvk::install_interrupt_handler();  // idempotent
  EXPECT_FALSE(icvk::interrupt_requested());
  StderrCapture capture;
  ASSERT_EQ(std::raise(SIGINT), 0);
  const std::string out = capture.text();
  EXPECT_TRUE(icvk::interrupt_requested());
  EXPECT_NE(out.find("interrupted: finishing the current sample"), std::string::npos) << out;
  icvk::clear_interrupt();
  EXPECT_FALSE(icvk::interrupt_requested());
}

TEST_F(Interrupt, SecondSigintExitsWith130) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        icvk::install_interrupt_handler();
        std::raise(SIGINT);
        std::raise(SIGINT);
        std::exit(0);  // not reached
      },
      ::testing::ExitedWithCode(130), "Ctrl-C again to quit");
}

TEST_F(Interrupt, ClearingReArmsTheFirstSigint) {
  icvk::install_interrupt_handler();
  StderrCapture capture;
  std::raise(SIGINT);
  icvk::clear_interrupt();
  std::raise(SIGINT);  // a first interrupt again, not an exit
  capture.text();
  EXPECT_TRUE(icvk::interrupt_requested());
}

}  // namespace
