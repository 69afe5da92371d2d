// The durable store: a torn or malformed tail is dropped and redone, finished rows are kept and
// never duplicated.
#include "cdpr/campaign/results_store.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace cdpr::campaign
