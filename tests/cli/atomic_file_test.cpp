// io::AtomicFile (docs/cli.md "Outputs"): a unique exclusive temporary beside the target, never through a link,
// renamed whole; an input this run reads is never overwritten; SIGTERM leaves no temporary.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "aramis/io/csv.hpp"

namespace fs = std::filesystem;
using aramis::io::AtomicFile;

namespace {

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("aramis_atomic_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string text(const fs::path& f) const {
    std::ifstream in(f);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::size_t entries() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
  }
  fs::path dir;
};

std::string block(char c) { return std::string(200000, c) + "\n"; }

}  // namespace

// Writers to one target at once: the result is one writer's whole content, never a mix.
TEST_F(AtomicFileTest, ConcurrentWritersNeverMix) {
  const fs::path target = dir / "out.csv";
  for (int trial = 0; trial < 8; ++trial) {
    std::vector<std::thread> writers;
    for (char c : {'a', 'b', 'c', 'd'})
      writers.emplace_back([&target, c] {
        AtomicFile f(target);
        const std::string s = block(c);
        for (std::size_t i = 0; i < s.size(); i += 4096)
          std::fwrite(s.data() + i, 1, std::min<std::size_t>(4096, s.size() - i), f.handle());
        f.commit();
      });
    for (auto& w : writers) w.join();
    const std::string got = text(target);
    EXPECT_TRUE(got == block('a') || got == block('b') || got == block('c') || got == block('d')) << trial;
    EXPECT_EQ(entries(), 1u) << "temporaries left behind";
  }
}

TEST_F(AtomicFileTest, NeverWritesThroughALinkOrOverAProtectedInput) {
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "keep";
  fs::create_symlink(victim, dir / "out.csv.tmp");
  {
    AtomicFile f(dir / "out.csv");
    std::fputs("new\n", f.handle());
    EXPECT_NE(f.temporary(), dir / "out.csv.tmp");
    f.commit();
  }
  EXPECT_EQ(text(victim), "keep");
  EXPECT_EQ(text(dir / "out.csv"), "new\n");
  aramis::io::protectFromOutput(victim);
  EXPECT_THROW(AtomicFile{victim}, aramis::io::OutputError);
  fs::create_symlink(victim, dir / "alias.txt");
  EXPECT_THROW(AtomicFile{dir / "alias.txt"}, aramis::io::OutputError);  // the same file by another name
  EXPECT_EQ(text(victim), "keep");
  EXPECT_THROW(AtomicFile{dir / "no-such-dir" / "x"}, aramis::io::OutputError);
}

TEST_F(AtomicFileTest, UncommittedLeavesNothing) {
  {
    AtomicFile f(dir / "out.csv");
    std::fputs("half", f.handle());
  }
  EXPECT_EQ(entries(), 0u);
}

// SIGTERM while writing: the handler removes the temporary and the process ends by the signal.
TEST_F(AtomicFileTest, SigtermLeavesNoTemporary) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    aramis::io::removeTemporariesOnSignal();
    AtomicFile f(dir / "out.csv");
    std::fputs("partial", f.handle());
    std::fflush(f.handle());
    ::raise(SIGTERM);
    ::_exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
  EXPECT_EQ(entries(), 0u);
}

TEST(AtomicNumbers, ShortestRoundTrip) {
  for (const double v : {1766400000.001, 0.1, 1.0 / 3.0, -2.5e-300, 123456789.123456789, 0.0}) {
    const std::string s = aramis::io::formatNumber(v);
    double back = 0;
    ASSERT_TRUE(aramis::io::parseFinite(s, back)) << s;
    EXPECT_EQ(back, v) << s;
  }
  EXPECT_EQ(aramis::io::formatNumber(0.5), "0.5");
}
