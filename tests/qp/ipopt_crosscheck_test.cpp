// Cross-check against Ipopt (an interior-point method, an independent algorithm and code base)
// on a battery of problems: the optimum of a strictly convex QP is unique, so x and the
// objective must agree.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cdpr/qp/dense_solver.hpp"
#include "qp_problems.hpp"

#if defined(CDPR_TESTS_WITH_IPOPT)
#include <coin/IpStdCInterface.h>

namespace cdpr::qp {
namespace {

// The QP as Ipopt callbacks: f = ½xᵀHx + gᵀx, constraints c(x) = [A x; Aeq x].
struct IpoptQp {
  const Problem* problem;
  MatrixX C;  // stacked [A; Aeq]
};

Bool eval_f(Index n, Number* x, Bool, Number* f, UserDataPtr data) {
  const auto& q = *static_cast<IpoptQp*>(data);
  const Eigen::Map<const VectorX> xv(x, n);
  *f = 0.5 * xv.dot(q.problem->H * xv) + q.problem->g.dot(xv);
  return TRUE;
}
Bool eval_grad_f(Index n, Number* x, Bool, Number* grad, UserDataPtr data) {
  const auto& q = *static_cast<IpoptQp*>(data);
  Eigen::Map<VectorX>(grad, n) = q.problem->H * Eigen::Map<const VectorX>(x, n) + q.problem->g;
  return TRUE;
}
Bool eval_g(Index n, Number* x, Bool, Index m, Number* c, UserDataPtr data) {
  const auto& q = *static_cast<IpoptQp*>(data);
  if (m > 0) Eigen::Map<VectorX>(c, m) = q.C * Eigen::Map<const VectorX>(x, n);
  return TRUE;
}
Bool eval_jac_g(Index n, Number*, Bool, Index m, Index, Index* row, Index* col, Number* values,
                UserDataPtr data) {
  const auto& q = *static_cast<IpoptQp*>(data);
  int k = 0;
  for (Index i = 0; i < m; ++i)
    for (Index j = 0; j < n; ++j, ++k) {
      if (values == nullptr) {
        row[k] = i;
        col[k] = j;
      } else {
        values[k] = q.C(i, j);
      }
    }
  return TRUE;
}
Bool eval_h(Index n, Number*, Bool, Number obj_factor, Index, Number*, Bool, Index, Index* row,
            Index* col, Number* values, UserDataPtr data) {
  const auto& q = *static_cast<IpoptQp*>(data);
  int k = 0;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j <= i; ++j, ++k) {
      if (values == nullptr) {
        row[k] = i;
        col[k] = j;
      } else {
        values[k] = obj_factor * q.problem->H(i, j);
      }
    }
  return TRUE;
}

struct IpoptAnswer {
  bool ok = false;
  VectorX x;
  double objective = 0.0;
  int status = 0;
};

IpoptAnswer solve_with_ipopt(const Problem& pr) {
  const int n = pr.num_variables(), m = pr.num_rows(), p = pr.num_equalities();
  IpoptQp data{&pr, MatrixX(m + p, n)};
  data.C << pr.A, pr.Aeq;
  const auto clip = [](double v) { return std::max(-1e20, std::min(1e20, v)); };
  std::vector<Number> xl(n), xu(n), cl(m + p), cu(m + p);
  for (int i = 0; i < n; ++i) {
    xl[i] = clip(pr.lb(i));
    xu[i] = clip(pr.ub(i));
  }
  for (int i = 0; i < m; ++i) {
    cl[i] = clip(pr.lA(i));
    cu[i] = clip(pr.uA(i));
  }
  for (int i = 0; i < p; ++i) cl[m + i] = cu[m + i] = pr.beq(i);
  IpoptProblem ip =
      CreateIpoptProblem(n, xl.data(), xu.data(), m + p, cl.data(), cu.data(), (m + p) * n,
                         n * (n + 1) / 2, 0, eval_f, eval_g, eval_grad_f, eval_jac_g, eval_h);
  const auto str = [&](const char* key, const char* value) {
    AddIpoptStrOption(ip, const_cast<char*>(key), const_cast<char*>(value));
  };
  AddIpoptIntOption(ip, const_cast<char*>("print_level"), 0);
  str("sb", "yes");
  str("hessian_constant", "yes");
  str("jac_c_constant", "yes");
  str("jac_d_constant", "yes");
  str("mu_strategy", "adaptive");
  // Ipopt's tol is absolute on its (gradient-scaled) NLP error; tension QPs have |f| ~ 1e8.
  AddIpoptNumOption(ip, const_cast<char*>("tol"), 1e-10);
  AddIpoptNumOption(ip, const_cast<char*>("acceptable_tol"), 1e-8);
  AddIpoptNumOption(ip, const_cast<char*>("bound_relax_factor"), 0.0);  // exact bounds
  AddIpoptIntOption(ip, const_cast<char*>("max_iter"), 3000);
  IpoptAnswer out;
  out.x = VectorX::Zero(n);
  for (int i = 0; i < n; ++i) {  // a start inside the box helps the barrier
    const bool lo = is_bound(pr.lb(i)), hi = is_bound(pr.ub(i));
    out.x(i) = lo && hi ? 0.5 * (pr.lb(i) + pr.ub(i))
               : lo     ? pr.lb(i) + 1.0
               : hi     ? pr.ub(i) - 1.0
                        : 0.0;
  }
  const ApplicationReturnStatus status =
      IpoptSolve(ip, out.x.data(), nullptr, &out.objective, nullptr, nullptr, nullptr, &data);
  FreeIpoptProblem(ip);
  out.ok = status == Solve_Succeeded || status == Solved_To_Acceptable_Level;
  out.status = static_cast<int>(status);
  return out;
}

struct Case {
  std::string name;
  Problem problem;
};

std::vector<Case> battery() {
  std::vector<Case> cases;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    test::RandomOptions o;
    o.n = 4 + static_cast<int>(3 * seed % 20);
    o.m = static_cast<int>(seed % 5) * 3;
    o.p = static_cast<int>(seed % 3);
    o.condition = seed % 4 == 0 ? 1e6 : 1e2;
    cases.push_back({"random " + std::to_string(seed), test::random_qp(seed, o)});
  }
  for (unsigned seed = 1; seed <= 10; ++seed) {
    test::PlantedOptions o;
    o.n = 8 + static_cast<int>(seed);
    o.m = 6;
    o.p = 2;
    o.zero_multiplier_fraction = seed % 2 == 0 ? 0.3 : 0.0;
    o.duplicate_rows = static_cast<int>(seed % 3);
    cases.push_back({"planted " + std::to_string(seed), test::planted_qp(seed, o).problem});
  }
  for (unsigned seed = 1; seed <= 6; ++seed) {
    cases.push_back({"tension " + std::to_string(seed), test::tension_qp(seed, true).exact});
    cases.push_back(
        {"tension fallback " + std::to_string(seed), test::tension_qp(seed, false).fallback});
  }
  for (unsigned seed = 1; seed <= 3; ++seed)
    cases.push_back({"mpc n=160 " + std::to_string(seed), test::mpc_like_qp(seed).problem});
  return cases;
}

TEST(DenseSolverIpopt, AgreesWithIpoptOnABattery) {
  const std::vector<Case> cases = battery();
  ASSERT_GE(cases.size(), 30u);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Problem& pr = c.problem;
    DenseSolver solver(pr.num_variables(), pr.num_rows(), pr.num_equalities());
    Result res;
    ASSERT_EQ(solver.solve(pr, res), Status::solved);
    const IpoptAnswer ref = solve_with_ipopt(pr);
    ASSERT_TRUE(ref.ok) << "Ipopt status " << ref.status;
    const double x_scale = std::max(1.0, ref.x.lpNorm<Eigen::Infinity>());
    EXPECT_LT((res.x - ref.x).lpNorm<Eigen::Infinity>() / x_scale, 1e-6);
    EXPECT_NEAR(res.objective, ref.objective, 1e-6 * std::max(1.0, std::abs(ref.objective)));
    // The active-set answer is exact: it can only be as good or better than the barrier's.
    EXPECT_LE(res.objective, ref.objective + 1e-9 * std::max(1.0, std::abs(ref.objective)));
  }
}

}  // namespace
}  // namespace cdpr::qp

#else
TEST(DenseSolverIpopt, DISABLED_NeedsIpopt) {}
#endif
