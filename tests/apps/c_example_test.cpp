// The C example (examples/03_c_closed_loop.c, through the C API's shared library) runs the same
// closed loop as `cdpr simulate`: on the paper scenario every sample's time, true pose and
// tensions are equal bit for bit, for every controller.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/paths.hpp"

namespace {
namespace fs = std::filesystem;

std::vector<std::vector<std::string>> read_csv(const fs::path& path, bool header) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  if (header) std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

int run(const std::string& command) {
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

class CExample : public ::testing::TestWithParam<const char*> {};

TEST_P(CExample, LoopEqualsCdprSimulateBitForBit) {
  const std::string controller = GetParam();
  const fs::path dir =
      fs::temp_directory_path() / ("cdpr_c_example_" + std::to_string(::getpid())) / controller;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scenario = cdpr::test::example_scenario();
  ASSERT_EQ(run(std::string("'") + CDPR_CLI_PATH + "' simulate '" + scenario + "' --controller " +
                controller + " --out '" + (dir / "sim").string() + "' --quiet --no-replay"),
            0);
  ASSERT_EQ(run(std::string("'") + CDPR_C_EXAMPLE_PATH + "' '" + scenario + "' " + controller +
                " '" + (dir / "c.csv").string() + "' >/dev/null"),
            0);
  const auto sim = read_csv(dir / "sim" / "timeseries.csv", true);
  const auto c = read_csv(dir / "c.csv", false);
  ASSERT_EQ(c.size(), sim.size());
  ASSERT_GT(sim.size(), 1000u);
  const int m = 8;
  for (std::size_t k = 0; k < sim.size(); ++k) {
    ASSERT_EQ(c[k].size(), 7u + m);
    // t and the true pose: columns 0..6 of both; the tensions: 15.. of simulate's, 7.. of ours.
    for (int j = 0; j < 7; ++j)
      ASSERT_EQ(std::strtod(c[k][j].c_str(), nullptr), std::strtod(sim[k][j].c_str(), nullptr))
          << "sample " << k << " column " << j;
    for (int i = 0; i < m; ++i)
      ASSERT_EQ(std::strtod(c[k][7 + i].c_str(), nullptr),
                std::strtod(sim[k][15 + i].c_str(), nullptr))
          << "sample " << k << " tension " << i + 1;
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Controllers, CExample, ::testing::Values("pid_plus", "smc", "mpc"));

}  // namespace
