// The durable store: a torn or malformed tail is dropped and redone, finished rows are kept and
// never duplicated.
#include "cdpr/campaign/results_store.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cdpr/io/campaign_file.hpp"
#include "support/paths.hpp"

namespace cdpr::campaign {
namespace {
namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ValidRunsPrefix, StopsAtATornOrMalformedLine) {
  const std::string h = "run,a,b";
  EXPECT_EQ(valid_runs_prefix("run,a,b\n0,x,y\n1,x,y\n", h, 3, 5).runs.size(), 2u);
  const ValidPrefix torn = valid_runs_prefix("run,a,b\n0,x,y\n1,x", h, 3, 5);
  EXPECT_EQ(torn.runs, std::vector<std::size_t>{0});
  EXPECT_EQ(torn.bytes, std::string("run,a,b\n0,x,y\n").size());
  EXPECT_EQ(valid_runs_prefix("run,a,b\n0,x,y\n1,x\n", h, 3, 5).runs.size(), 1u);   // 2 fields
  EXPECT_EQ(valid_runs_prefix("run,a,b\n9,x,y\n", h, 3, 5).runs.size(), 0u);        // run ≥ count
  EXPECT_EQ(valid_runs_prefix("run,a,b\n0,\"x,1\",y\n", h, 3, 5).runs.size(), 1u);  // quoted
  EXPECT_EQ(valid_runs_prefix("other\n0,x,y\n", h, 3, 5).bytes, 0u);
}

TEST(ResultsStore, ResumeKeepsFinishedRowsDropsATornLineAndNeverDuplicates) {
  const io::Campaign c =
      io::load_campaign(test::source_dir() + "/tests/campaign/data/tiny_campaign.yaml");
  const fs::path dir = fs::temp_directory_path() / ("cdpr-store-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::size_t fields = runs_csv_fields(c);
  auto row = [&](std::size_t run) {
    std::string r = std::to_string(run);
    for (std::size_t i = 1; i < fields; ++i) r += ",v";
    return RunResult{run, r, false, 0.5, 0.25};
  };
  {
    ResultsStore store(dir.string(), c, false);
    store.append(row(3), "t0");
    store.append(row(5), "t1");
    store.append(row(3), "t0");  // again: ignored
    EXPECT_EQ(store.done_count(), 2u);
  }
  // A kill in the middle of the next write leaves a torn line.
  std::ofstream(dir / "runs.csv", std::ios::app) << "7,v,v";
  {
    ResultsStore store(dir.string(), c, true);
    EXPECT_EQ(store.done_count(), 2u);
    EXPECT_TRUE(store.done()[3] && store.done()[5] && !store.done()[7]);
    store.append(row(7), "t0");
  }
  const std::string text = read(dir / "runs.csv");
  EXPECT_EQ(text,
            runs_csv_header(c) + "\n" + row(3).row + "\n" + row(5).row + "\n" + row(7).row + "\n");
  // Without --resume the campaign starts over.
  { ResultsStore store(dir.string(), c, false); }
  EXPECT_EQ(read(dir / "runs.csv"), runs_csv_header(c) + "\n");
  fs::remove_all(dir);
}

struct ResultsStoreOnDisk : ::testing::Test {
  const io::Campaign c =
      io::load_campaign(test::source_dir() + "/tests/campaign/data/tiny_campaign.yaml");
  const fs::path dir =
      fs::temp_directory_path() / ("cdpr-store-" + std::to_string(::getpid()) + "-" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  ResultsStoreOnDisk() { fs::remove_all(dir); }
  ~ResultsStoreOnDisk() override { fs::remove_all(dir); }
  RunResult row(std::size_t run) const {
    std::string r = std::to_string(run);
    for (std::size_t i = 1; i < runs_csv_fields(c); ++i) r += ",v";
    return RunResult{run, r, false, 0.5, 0.25};
  }
};

TEST_F(ResultsStoreOnDisk, FinishLeavesTheRowsInRunOrder) {
  {
    ResultsStore store(dir.string(), c, false);
    for (const std::size_t run : {5u, 0u, 11u, 3u}) store.append(row(run), "t0");
    store.finish();
  }
  EXPECT_EQ(read(dir / "runs.csv"), runs_csv_header(c) + "\n" + row(0).row + "\n" + row(3).row +
                                        "\n" + row(5).row + "\n" + row(11).row + "\n");
  // Resumed, the sorted file is read back whole and the new row takes its place.
  {
    ResultsStore store(dir.string(), c, true);
    EXPECT_EQ(store.done_count(), 4u);
    store.append(row(1), "t0");
    store.finish();
  }
  EXPECT_EQ(read(dir / "runs.csv"), runs_csv_header(c) + "\n" + row(0).row + "\n" + row(1).row +
                                        "\n" + row(3).row + "\n" + row(5).row + "\n" + row(11).row +
                                        "\n");
}

TEST_F(ResultsStoreOnDisk, ARunWithItsRowHasItsTimingLineWhereverTheWritingStops) {
  // The process stops between its writes (here: a file-size limit makes the second-written
  // file's write fail, as a kill there would end it). timing.csv is made long, so that it is the
  // file that hits the limit while runs.csv still has room.
  { ResultsStore store(dir.string(), c, false); }
  {
    std::ofstream timing(dir / "timing.csv", std::ios::app);
    for (int i = 0; i < 2000; ++i) timing << "0,0.5,0.25,t0\n";
  }
  const auto timing_bytes = static_cast<rlim_t>(fs::file_size(dir / "timing.csv"));
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);  // a write past the limit fails with EFBIG instead
    const rlimit limit{timing_bytes, timing_bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      ResultsStore store(dir.string(), c, true);
      store.append(row(4), "t0");
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << "the write past the limit did not fail";
  const std::string runs = read(dir / "runs.csv"), timing = read(dir / "timing.csv");
  const bool has_row = runs.find("\n4,") != std::string::npos;
  const bool has_timing = timing.find("\n4,") != std::string::npos;
  EXPECT_TRUE(!has_row || has_timing) << "run 4 has its row but no timing line";
}

}  // namespace
}  // namespace cdpr::campaign
