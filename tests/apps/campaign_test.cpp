// `cdpr campaign` end to end: the same runs.csv rows under --jobs 1, --jobs 2, mpirun -n 2 and two
// shards; a row equals the single run of its variant; SIGKILL + --resume loses and repeats nothing.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>
#include <vector>

#include "support/paths.hpp"

namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string campaign_file() {
  return cdpr::test::source_dir() + "/tests/campaign/data/tiny_campaign.yaml";
}

fs::path scratch_root() {
  return fs::temp_directory_path() / ("cdpr_campaign_" + std::to_string(::getpid()));
}

fs::path scratch(const std::string& name) {
  const fs::path d = scratch_root() / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

int shell(const std::string& cmd) {
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

int campaign(const fs::path& out, const std::string& extra, const std::string& prefix = "",
             const std::string& file = campaign_file()) {
  return shell(prefix + "'" + CDPR_CLI_PATH + "' campaign '" + file + "' --out '" + out.string() +
               "' --quiet --no-figures " + extra + " 2>'" + out.string() + ".err'");
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The header and the rows sorted by run (rows may come in any order).
struct Rows {
  std::string header;
  std::map<long, std::string> by_run;
  std::size_t count = 0;
};
Rows rows_of(const fs::path& csv) {
  Rows r;
  const std::vector<std::string> ls = lines(slurp(csv));
  if (ls.empty()) return r;
  r.header = ls[0];
  for (std::size_t i = 1; i < ls.size(); ++i, ++r.count) r.by_run[std::stol(ls[i])] = ls[i];
  return r;
}

const Rows& reference() {
  static const Rows ref = [] {
    const fs::path out = scratch("jobs1");
    EXPECT_EQ(campaign(out, "--jobs 1"), 0) << slurp(out.string() + ".err");
    return rows_of(out / "runs.csv");
  }();
  return ref;
}

TEST(CliCampaign, JobsOneGivesEveryRunOnceWithItsStatus) {
  const Rows& ref = reference();
  ASSERT_EQ(ref.count, 12u);
  ASSERT_EQ(ref.by_run.size(), 12u);
  EXPECT_EQ(ref.by_run.rbegin()->first, 11);
  EXPECT_EQ(ref.header.rfind("run,controller,sample,trajectory.max_velocity,", 0), 0u);
  // The steps on the limits, appended after the first columns (which keep their order).
  const std::string tail =
      ",status,max_cable_tension,min_cable_tension,stop_time,message,"
      "bound_steps,rate_limited_steps";
  ASSERT_GE(ref.header.size(), tail.size());
  EXPECT_EQ(ref.header.substr(ref.header.size() - tail.size()), tail) << ref.header;
  for (const auto& [run, row] : ref.by_run) {
    EXPECT_NE(row.find(",completed,"), std::string::npos) << row;
    // The last two fields are counts (an MPC row: its rate column counts against its cap).
    const std::size_t last = row.rfind(','), before = row.rfind(',', last - 1);
    EXPECT_EQ(row.find_first_not_of("0123456789", before + 1), last) << row;
    EXPECT_EQ(row.find_first_not_of("0123456789", last + 1), std::string::npos) << row;
  }
}

TEST(CliCampaign, JobsTwoGivesTheSameRows) {
  const fs::path out = scratch("jobs2");
  ASSERT_EQ(campaign(out, "--jobs 2"), 0) << slurp(out.string() + ".err");
  const Rows r = rows_of(out / "runs.csv");
  EXPECT_EQ(r.header, reference().header);
  EXPECT_EQ(r.count, 12u);
  EXPECT_EQ(r.by_run, reference().by_run);
  EXPECT_EQ(lines(slurp(out / "timing.csv")).size(), 13u);
}

TEST(CliCampaign, TwoShardsTogetherGiveTheSameRows) {
  const fs::path a = scratch("shard1"), b = scratch("shard2");
  ASSERT_EQ(campaign(a, "--jobs 1 --shard 1/2"), 0) << slurp(a.string() + ".err");
  ASSERT_EQ(campaign(b, "--jobs 1 --shard 2/2"), 0) << slurp(b.string() + ".err");
  Rows ra = rows_of(a / "runs.csv");
  const Rows rb = rows_of(b / "runs.csv");
  EXPECT_EQ(ra.header, reference().header);
  EXPECT_EQ(rb.header, reference().header);
  EXPECT_EQ(ra.count + rb.count, 12u);
  for (const auto& [run, row] : rb.by_run) EXPECT_TRUE(ra.by_run.emplace(run, row).second);
  EXPECT_EQ(ra.by_run, reference().by_run);
}

TEST(CliCampaign, MpirunWithTwoProcessesGivesTheSameRows) {
#ifndef CDPR_MPIEXEC
  GTEST_SKIP() << "cdpr built without MPI";
#else
  const fs::path out = scratch("mpi");
  const std::string root = ::geteuid() == 0 ? "--allow-run-as-root " : "";
  ASSERT_EQ(
      // OpenMPI keeps allocations until exit: LeakSanitizer (the sanitizer build) would fail ranks.
      campaign(out, "",
               std::string("ASAN_OPTIONS=detect_leaks=0 '") + CDPR_MPIEXEC + "' " + root +
                   "--oversubscribe -n 2 "),
      0)
      << slurp(out.string() + ".err");
  const Rows r = rows_of(out / "runs.csv");
  EXPECT_EQ(r.count, 12u);
  EXPECT_EQ(r.by_run, reference().by_run);
  // The MPI driver ran them (its workers are ranks, the pool's are threads). Which rank ran how
  // many depends on when each started: not checked.
  const std::string timing = slurp(out / "timing.csv");
  EXPECT_NE(timing.find(",rank0\n"), std::string::npos) << timing;
  EXPECT_EQ(timing.find(",thread"), std::string::npos) << timing;
#endif
}

TEST(CliCampaign, ARowEqualsTheSingleRunOfItsVariant) {
  const fs::path out = scratch("run5");
  ASSERT_EQ(campaign(out, "--run 5"), 0) << slurp(out.string() + ".err");
  const std::vector<std::string> row = lines(slurp(out / "row.csv"));
  ASSERT_EQ(row.size(), 2u);
  EXPECT_EQ(row[0], reference().header);
  EXPECT_EQ(row[1], reference().by_run.at(5));
  // And `cdpr simulate` on the variant's scenario gives the metrics of the row, to the bit.
  const fs::path sim = scratch("run5_simulate");
  const std::vector<std::string> header_cells = [&] {
    std::vector<std::string> cells;
    std::stringstream s(row[0]);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    return cells;
  }();
  std::vector<std::string> cells;
  {
    std::stringstream s(row[1]);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
  }
  ASSERT_EQ(
      shell(std::string("'") + CDPR_CLI_PATH + "' simulate '" + (out / "scenario.yaml").string() +
            "' --controller " + cells[1] + " --quiet --out '" + sim.string() + "'"),
      0);
  const auto metrics = nlohmann::json::parse(slurp(sim / "metrics.json"));
  const auto from_run = nlohmann::json::parse(slurp(out / "metrics.json"));
  for (std::size_t i = 0; i < header_cells.size(); ++i) {
    const std::string& h = header_cells[i];
    if (!metrics.contains(h) || !metrics[h].is_number()) continue;
    EXPECT_EQ(std::stod(cells[i]), metrics[h].get<double>()) << h;
    EXPECT_EQ(from_run[h].get<double>(), metrics[h].get<double>()) << h;
  }
}

TEST(CliCampaign, SigkillThenResumeLosesAndRepeatsNothing) {
  const fs::path out = scratch("killed");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cli = CDPR_CLI_PATH, file = campaign_file(), dir = out.string();
    ::execl(cli.c_str(), cli.c_str(), "campaign", file.c_str(), "--out", dir.c_str(), "--jobs", "1",
            "--quiet", "--no-figures", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Kill it once a few runs are stored, in the middle of the campaign.
  for (int i = 0; i < 3000 && lines(slurp(out / "runs.csv")).size() < 4; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  // A torn last line, as a kill during the write leaves it.
  std::ofstream(out / "runs.csv", std::ios::app) << "11,smc,2,0.4";
  const Rows before = rows_of(out / "runs.csv");
  const std::size_t finished = before.count - 1;  // without the torn line
  ASSERT_GE(finished, 3u);
  ASSERT_LT(finished, 12u) << "the campaign ended before the kill: make it longer";
  const std::size_t timing_before = lines(slurp(out / "timing.csv")).size();

  ASSERT_EQ(campaign(out, "--jobs 2 --resume"), 0) << slurp(out.string() + ".err");
  const Rows after = rows_of(out / "runs.csv");
  EXPECT_EQ(after.count, 12u);  // no duplicate, nothing missing
  EXPECT_EQ(after.by_run, reference().by_run);
  // The resumed session ran exactly the runs that had no complete row.
  const std::vector<std::string> timing = lines(slurp(out / "timing.csv"));
  std::set<long> rerun;
  for (std::size_t i = timing_before; i < timing.size(); ++i) rerun.insert(std::stol(timing[i]));
  EXPECT_EQ(rerun.size(), 12u - finished);
  for (const auto& [run, row] : before.by_run) {
    if (row.find(",completed,") != std::string::npos) {
      EXPECT_EQ(rerun.count(run), 0u) << run;
    }
  }
}

// A campaign of 4 short runs (PID+ only, 4 samples), cheap enough for every folder test (the
// sanitizer run included), in the scratch folder with `from` -> `to` applied to its text.
std::string small_campaign(const std::string& name, const std::string& from = "",
                           const std::string& to = "", bool relative_scenario = false) {
  const fs::path scenario = cdpr::test::source_dir() + "/tests/campaign/data/tiny_scenario.yaml";
  std::string text =
      "scenario: " +
      (relative_scenario ? fs::relative(scenario, scratch_root()) : scenario).string() +
      "\ncontrollers: [pid_plus]\nseed: 7\nsamples: 4\nvary:\n"
      "  trajectory.max_velocity: {values: [0.2]}\n"
      "  plant.perturb.mass_scale: {uniform: [0.9, 1.1]}\n";
  if (!from.empty()) text.replace(text.find(from), from.size(), to);
  const fs::path path = scratch(name + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

// The folder of the small campaign, run with --jobs 1.
fs::path small_folder(const std::string& name) {
  const fs::path out = scratch(name);
  EXPECT_EQ(campaign(out, "--jobs 1", "", small_campaign(name + "_campaign")), 0)
      << slurp(out.string() + ".err");
  return out;
}

TEST(CliCampaign, ResumeRefusesTheFolderOfAnotherCampaignAndKeepsItsRows) {
  const fs::path out = small_folder("other_campaign");
  const std::string before = slurp(out / "runs.csv");
  ASSERT_EQ(lines(before).size(), 5u);
  for (const auto& [from, to, says] :
       {std::tuple{"seed: 7", "seed: 8", "seed: 7 there, 8 here"},
        std::tuple{"samples: 4", "samples: 5", "samples: 4 there, 5 here"},
        std::tuple{"[0.2]", "[0.3]", "another base scenario, vary values"}}) {
    EXPECT_EQ(campaign(out, "--resume", "", small_campaign("edited", from, to)), 2) << to;
    const std::string err = slurp(out.string() + ".err");
    EXPECT_NE(err.find("--resume"), std::string::npos) << err;
    EXPECT_NE(err.find(says), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_EQ(slurp(out / "runs.csv"), before);  // untouched
  }
  // The same campaign from another file, with a comment and its scenario named by a relative
  // path, is the same campaign: nothing to run, nothing changed.
  const std::string timing = slurp(out / "timing.csv");
  const std::string same = small_campaign("moved", "scenario:", "# moved\nscenario:", true);
  EXPECT_EQ(campaign(out, "--resume", "", same), 0) << slurp(out.string() + ".err");
  EXPECT_EQ(slurp(out / "timing.csv"), timing);
  EXPECT_EQ(slurp(out / "runs.csv"), before);
}

TEST(CliCampaign, ResumeRefusesRowsThatNoManifestVouchesFor) {
  const fs::path out = small_folder("no_manifest");
  fs::remove(out / "campaign_manifest.txt");
  EXPECT_EQ(campaign(out, "--resume", "", small_campaign("no_manifest_campaign")), 2);
  EXPECT_NE(slurp(out.string() + ".err").find("campaign_manifest.txt"), std::string::npos);
}

// Holds DIR/campaign.lock as a running campaign does (no race: the lock is taken before).
class HeldLock {
 public:
  explicit HeldLock(const fs::path& dir) {
    fs::create_directories(dir);
    fd_ = ::open((dir / "campaign.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    locked_ = fd_ >= 0 && ::flock(fd_, LOCK_EX | LOCK_NB) == 0;
  }
  ~HeldLock() { ::close(fd_); }
  bool locked() const { return locked_; }

 private:
  int fd_ = -1;
  bool locked_ = false;
};

TEST(CliCampaign, ASecondCampaignOnAFolderInUseRefusesAndTouchesNothing) {
  for (const std::string resume : {"", "--resume"}) {
    const fs::path out = small_folder("locked");
    const std::string before = slurp(out / "runs.csv");
    const HeldLock lock(out);
    ASSERT_TRUE(lock.locked());
    EXPECT_EQ(campaign(out, "--jobs 1 " + resume, "", small_campaign("locked_campaign")), 2);
    const std::string err = slurp(out.string() + ".err");
    EXPECT_NE(err.find("campaign.lock"), std::string::npos) << err;
    EXPECT_EQ(slurp(out / "runs.csv"), before);
  }
}

TEST(CliCampaign, RefusalsUnderMpirunExitTwoOnEveryRank) {
#ifndef CDPR_MPIEXEC
  GTEST_SKIP() << "cdpr built without MPI";
#else
  const std::string mpirun = std::string("ASAN_OPTIONS=detect_leaks=0 '") + CDPR_MPIEXEC + "' " +
                             (::geteuid() == 0 ? "--allow-run-as-root " : "") +
                             "--oversubscribe -n 2 ";
  const fs::path out = small_folder("mpi_refusals");
  const std::string before = slurp(out / "runs.csv");
  EXPECT_EQ(campaign(out, "--resume", mpirun, small_campaign("mpi_seed", "seed: 7", "seed: 8")), 2);
  EXPECT_NE(slurp(out.string() + ".err").find("seed: 7 there"), std::string::npos);
  {
    const HeldLock lock(out);
    ASSERT_TRUE(lock.locked());
    EXPECT_EQ(campaign(out, "", mpirun, small_campaign("mpi_locked")), 2);
    EXPECT_NE(slurp(out.string() + ".err").find("campaign.lock"), std::string::npos);
  }
  EXPECT_EQ(slurp(out / "runs.csv"), before);
#endif
}

TEST(CliCampaign, AfterASessionRowsAreInRunOrder) {
  // A folder whose rows came in another order (as threads and ranks finish them), two runs
  // missing: --resume adds them and leaves every row in run order, the file of a --jobs 1 run.
  const fs::path in_order = small_folder("in_order");
  const fs::path out = scratch("unordered");
  fs::copy(in_order, out, fs::copy_options::recursive);
  std::vector<std::string> ls = lines(slurp(out / "runs.csv"));
  ASSERT_EQ(ls.size(), 5u);
  std::reverse(ls.begin() + 1, ls.end());
  ls.erase(ls.begin() + 1, ls.begin() + 3);  // runs 3, 2
  {
    std::ofstream f(out / "runs.csv", std::ios::trunc);
    for (const std::string& l : ls) f << l << "\n";
  }
  ASSERT_EQ(campaign(out, "--jobs 2 --resume", "", small_campaign("unordered_campaign")), 0)
      << slurp(out.string() + ".err");
  EXPECT_EQ(slurp(out / "runs.csv"), slurp(in_order / "runs.csv"));
}

TEST(CliCampaign, ARunsScenarioNamesEveryFileByItsAbsolutePath) {
  // A scenario with a recorded trajectory beside it (relative path): the --run K scenario.yaml
  // written elsewhere must still find it, from any working folder.
  const fs::path dir = scratch("csv_campaign");
  fs::create_directories(dir);
  std::ofstream(dir / "path.csv") << "t,x,y,z,roll,pitch,yaw\n0,0,0,3,0,0,0\n"
                                     "0.5,0.01,0,3,0,0,0\n1.0,0.02,0,3,0,0,0\n";
  std::string scenario =
      slurp(cdpr::test::source_dir() + "/tests/campaign/data/tiny_scenario.yaml");
  scenario.replace(scenario.find("../../../robots/cogiro.yaml"), 27,
                   cdpr::test::source_dir() + "/robots/cogiro.yaml");
  const std::size_t start = scenario.find("  start:"), hold = scenario.find("  max_velocity:");
  scenario.replace(start, hold - start, "  csv: path.csv\n");
  std::ofstream(dir / "scenario.yaml") << scenario;
  std::ofstream(dir / "campaign.yaml")
      << "scenario: scenario.yaml\ncontrollers: [pid_plus]\nseed: 1\nsamples: 2\n";
  const fs::path out = scratch("csv_run1");
  ASSERT_EQ(campaign(out, "--run 1", "", (dir / "campaign.yaml").string()), 0)
      << slurp(out.string() + ".err");
  const fs::path elsewhere = scratch("csv_elsewhere");
  fs::create_directories(elsewhere);
  EXPECT_EQ(shell("cd '" + elsewhere.string() + "' && '" + CDPR_CLI_PATH + "' simulate '" +
                  (out / "scenario.yaml").string() +
                  "' --controller pid_plus --quiet --no-replay --out sim 2>'" + elsewhere.string() +
                  ".err'"),
            0)
      << slurp(elsewhere.string() + ".err");
  EXPECT_EQ(nlohmann::json::parse(slurp(elsewhere / "sim" / "metrics.json"))["max_tension"],
            nlohmann::json::parse(slurp(out / "metrics.json"))["max_tension"]);
}

TEST(CliCampaign, AShardIsIOfKInDigits) {
  for (const std::string shard : {"1/-1", "0/2", "1/0", "3/2", "+1/2", "1/2x", "1/", "/2", "1"}) {
    const fs::path out = scratch("bad_shard");
    EXPECT_EQ(campaign(out, "--shard '" + shard + "'"), 2) << shard;
    EXPECT_NE(slurp(out.string() + ".err").find("--shard"), std::string::npos) << shard;
    EXPECT_FALSE(fs::exists(out)) << shard;
  }
}

TEST(CliCampaign, BadArgumentsAndFilesFailWithOneLineBeforeAnythingRuns) {
  const fs::path out = scratch("bad");
  EXPECT_EQ(campaign(out, "--shard 3/2"), 2);
  const std::string err = slurp(out.string() + ".err");
  EXPECT_NE(err.find("--shard"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out / "runs.csv"));
  EXPECT_EQ(campaign(out, "--run 12"), 2);
  EXPECT_NE(slurp(out.string() + ".err").find("--run"), std::string::npos);
}

}  // namespace
