// The QP dump of `cdpr simulate --controller mpc --dump-qp`: every line is the contract's canonical
// problem, and an independent algorithm (the dense dual active-set solver, not the primal solver the
// MPC runs) finds the same solution on it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/kkt.hpp"
#include "support/paths.hpp"

namespace {
namespace fs = std::filesystem;

Eigen::VectorXd vec(const nlohmann::json& a) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<Eigen::Index>(i)] = a[i].get<double>();
  return v;
}

TEST(QpDump, DumpedProblemsAreCanonicalAndIndependentlyReproducible) {
  const fs::path dir = fs::temp_directory_path() / ("cdpr_dump_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path dump = dir / "qp.jsonl";
  const std::string cmd = std::string("'") + CDPR_CLI_PATH + "' simulate '" +
                          cdpr::test::example_scenario() + "' --controller mpc --out '" +
                          (dir / "run").string() + "' --quiet --dump-qp '" + dump.string() +
                          "' --dump-from 1.995 --dump-to 2.03 2>'" + (dir / "err").string() + "'";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0);

  std::ifstream in(dump);
  std::string line;
  int lines = 0;
  double previous_t = -1.0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    ++lines;
    const int n = j["n"].get<int>(), m = j["m"].get<int>();
    ASSERT_EQ(n, 160);  // 8 cables × horizon 20
    ASSERT_EQ(m, 160);  // rate rows, the first against the applied tension
    ASSERT_EQ(j["H"].size(), static_cast<std::size_t>(n * n));
    ASSERT_EQ(j["A"].size(), static_cast<std::size_t>(m * n));
    const double t = j["t"].get<double>();
    EXPECT_GE(t, 1.995 - 1e-9);
    EXPECT_LE(t, 2.03 + 1e-9);
    EXPECT_GT(t, previous_t);
    previous_t = t;

    cdpr::qp::Problem p = cdpr::qp::Problem::zeros(n, m, 0);
    const Eigen::VectorXd H = vec(j["H"]), A = vec(j["A"]);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) p.H(r, c) = H[r * n + c];
    for (int r = 0; r < m; ++r)
      for (int c = 0; c < n; ++c) p.A(r, c) = A[r * n + c];
    p.g = vec(j["g"]);
    p.lb = vec(j["lb"]);
    p.ub = vec(j["ub"]);
    p.lA = vec(j["lA"]);
    p.uA = vec(j["uA"]);
    const Eigen::VectorXd x_cdpr = vec(j["x"]);
    EXPECT_EQ(j["status"].get<std::string>(), "solved");

    cdpr::qp::DenseSolver independent(n, m, 0);
    cdpr::qp::Result r;
    ASSERT_EQ(independent.solve(p, r), cdpr::qp::Status::solved) << "t = " << t;
    const double scale = std::max(1.0, r.x.cwiseAbs().maxCoeff());
    EXPECT_LE((r.x - x_cdpr).cwiseAbs().maxCoeff(), 1e-6 * scale) << "t = " << t;
    // The dumped x itself is feasible.
    EXPECT_TRUE((x_cdpr.array() >= p.lb.array() - 1e-6).all() && (x_cdpr.array() <= p.ub.array() + 1e-6).all());
    const Eigen::VectorXd Ax = p.A * x_cdpr;
    EXPECT_TRUE((Ax.array() >= p.lA.array() - 1e-6).all() && (Ax.array() <= p.uA.array() + 1e-6).all());
  }
  EXPECT_GE(lines, 35);  // one line per 1 ms step in [1.995, 2.03]
  EXPECT_LE(lines, 37);
  fs::remove_all(dir);
}

}  // namespace
