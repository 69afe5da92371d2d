// `cdpr prediction` end to end: the contract's prediction.csv, and on the committed fast turning
// move (scenarios/paper_turn.yaml) the claim docs/prediction.md makes: the LTV model's last-stage
// error is below the LTI model's. Bad input: one line, exit 2, nothing written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/paths.hpp"

namespace {
namespace fs = std::filesystem;

struct Output {
  int status = -1;
  std::string err;
};

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("cdpr_prediction_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Output run(const std::string& args, const fs::path& dir) {
  const std::string cmd = std::string("'") + CDPR_CLI_PATH + "' " + args + " >/dev/null 2>'" +
                          (dir / "stderr").string() + "'";
  const int raw = std::system(cmd.c_str());
  Output o;
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(dir / "stderr");
  std::stringstream ss;
  ss << in.rdbuf();
  o.err = ss.str();
  return o;
}

std::string scenario(const std::string& name) {
  return (fs::path(cdpr::test::source_dir()) / "scenarios" / name).string();
}

struct Row {
  double t;
  std::string model;
  int stage;
  double e_trans, e_rot;
};

TEST(PredictionCli, TurningMoveCsvHasTheContractColumnsAndLtvBeatsLti) {
  const fs::path dir = temp_dir("turn");
  const fs::path out = dir / "out";
  const Output o = run("prediction '" + scenario("paper_turn.yaml") + "' --out '" + out.string() +
                           "' --every 5 --no-figures --quiet",
                       dir);
  ASSERT_EQ(o.status, 0) << o.err;
  std::ifstream in(out / "prediction.csv");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "t,model,stage,e_trans,e_rot");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string t, model, stage, e_trans, e_rot;
    ASSERT_TRUE(std::getline(ss, t, ',') && std::getline(ss, model, ',') &&
                std::getline(ss, stage, ',') && std::getline(ss, e_trans, ',') &&
                std::getline(ss, e_rot))
        << line;
    rows.push_back({std::stod(t), model, std::stoi(stage), std::stod(e_trans), std::stod(e_rot)});
  }
  const int horizon = 20;  // controllers.mpc.horizon of paper_turn.yaml
  ASSERT_FALSE(rows.empty());
  ASSERT_EQ(rows.size() % (2 * horizon), 0u);
  const std::size_t samples = rows.size() / (2 * horizon);
  EXPECT_GT(samples, 200u);  // 5.5 s at 5 ms, every 5th step
  std::map<std::string, double> last_trans, last_rot;
  for (std::size_t s = 0; s < samples; ++s) {
    for (int m = 0; m < 2; ++m) {
      for (int k = 1; k <= horizon; ++k) {
        const Row& r =
            rows[(s * 2 + static_cast<std::size_t>(m)) * horizon + static_cast<std::size_t>(k - 1)];
        ASSERT_EQ(r.model, m == 0 ? "lti" : "ltv");
        ASSERT_EQ(r.stage, k);
        ASSERT_EQ(r.t, rows[s * 2 * horizon].t);
        ASSERT_TRUE(std::isfinite(r.e_trans) && r.e_trans >= 0.0) << line;
        ASSERT_TRUE(std::isfinite(r.e_rot) && r.e_rot >= 0.0) << line;
        if (k == horizon) {
          last_trans[r.model] += r.e_trans / static_cast<double>(samples);
          last_rot[r.model] += r.e_rot / static_cast<double>(samples);
        }
      }
    }
    // Stage 1 comes from the same model (discretised at y_0) in both: the same numbers.
    EXPECT_EQ(rows[s * 2 * horizon].e_trans, rows[(s * 2 + 1) * horizon].e_trans);
  }
  // The claim on the turning move (measured: 0.51 vs 0.39 mm, 0.54 vs 0.26 mrad).
  EXPECT_LT(last_trans["ltv"], 0.9 * last_trans["lti"]);
  EXPECT_LT(last_rot["ltv"], 0.7 * last_rot["lti"]);
  EXPECT_TRUE(fs::exists(out / "report.md"));
  EXPECT_TRUE(fs::exists(out / "samples.csv"));
  EXPECT_FALSE(fs::exists(out / "fig_error_vs_stage.png"));  // --no-figures
}

TEST(PredictionCli, BadInputIsOneLineExitTwoAndWritesNothing) {
  const fs::path dir = temp_dir("bad");
  const fs::path out = dir / "out";
  Output o = run("prediction '" + scenario("paper_turn.yaml") + "' --out '" + out.string() +
                     "' --every 0 --no-figures",
                 dir);
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("--every"), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_FALSE(fs::exists(out));

  // A scenario without an MPC: the field is named.
  const fs::path no_mpc = dir / "no_mpc.yaml";
  {
    std::ifstream in(scenario("paper_disturbance.yaml"));
    std::ofstream file(no_mpc);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("  mpc:", 0) == 0) continue;
      if (line.rfind("robot:", 0) == 0)
        line = "robot: " +
               (fs::path(cdpr::test::source_dir()) / "robots" / "hephaestus_standin.yaml").string();
      file << line << "\n";
    }
  }
  o = run("prediction '" + no_mpc.string() + "' --out '" + out.string() + "' --no-figures", dir);
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("controllers.mpc"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out));

  // A sweep that does not exist fails before the first run.
  o = run("prediction '" + scenario("paper_turn.yaml") + "' --sweep '" +
              (dir / "missing.yaml").string() + "' --out '" + out.string() + "' --no-figures",
          dir);
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
