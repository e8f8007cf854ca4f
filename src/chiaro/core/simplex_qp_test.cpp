// The budget-simplex QP against closed forms and the KKT conditions.
#include "chiaro/core/simplex_qp.h"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numeric>
#include <random>

using namespace chiaro;

namespace {
/// Euclidean projection of c onto {x >= 0, sum x <= D}: max(c - tau, 0) with tau >= 0 the
/// smallest that meets the budget (found by bisection; independent of the solver).
std::vector<double> project(const std::vector<double>& c, double D) {
    auto sumAt = [&](double tau) {
        double s = 0;
        for (double v : c) s += std::max(v - tau, 0.0);
        return s;
    };
    double lo = 0, hi = *std::max_element(c.begin(), c.end()) + 1;
    if (sumAt(0) > D)
        for (int i = 0; i < 200; ++i) ((sumAt(0.5 * (lo + hi)) > D) ? lo : hi) = 0.5 * (lo + hi);
    else
        hi = 0;
    std::vector<double> x(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) x[i] = std::max(c[i] - hi, 0.0);
    return x;
}
} // namespace

TEST(SimplexQp, IdentityHessianIsTheProjectionOntoTheBudgetSimplex) {
    std::mt19937 rng(7);
    std::normal_distribution<double> N(0.3, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
        const std::size_t n = 5 + std::size_t(trial) * 7;
        std::vector<double> c(n), H(n * n, 0.0), f(n);
        for (std::size_t i = 0; i < n; ++i) c[i] = N(rng), H[i * n + i] = 1, f[i] = -c[i];
        const double D = trial % 3 == 0 ? 1e3 : 0.5 + 0.1 * trial; // some budgets not binding
        std::vector<double> x(n, 0.0);
        const SimplexQpResult r = solveSimplexQp(H, f, D, x);
        ASSERT_TRUE(r.optimal) << trial;
        const auto expected = project(c, D);
        for (std::size_t i = 0; i < n; ++i)
            EXPECT_NEAR(x[i], expected[i], 1e-9) << trial << " " << i;
    }
}

TEST(SimplexQp, RandomProblemsMeetTheKktConditions) {
    std::mt19937 rng(11);
    std::normal_distribution<double> N(0, 1);
    for (int trial = 0; trial < 20; ++trial) {
        const std::size_t n = 3 + std::size_t(trial) * 8, m = n + 5;
        // H = A^T A, well-posed; f pushes some variables to their bound.
        std::vector<double> A(m * n), H(n * n, 0.0), f(n);
        for (double& v : A) v = N(rng);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j)
                for (std::size_t k = 0; k < m; ++k) H[i * n + j] += A[k * n + i] * A[k * n + j];
        for (double& v : f) v = 3 * N(rng);
        const double D = 0.2 + 0.3 * trial;
        std::vector<double> x(n, D / double(n));
        const SimplexQpResult r = solveSimplexQp(H, f, D, x);
        ASSERT_TRUE(r.optimal) << trial;
        // Feasible; g_i + lambda = 0 where x_i > 0 and >= 0 where x_i = 0; lambda >= 0, and
        // lambda = 0 unless the budget is spent.
        std::vector<double> g(f);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j) g[i] += H[i * n + j] * x[j];
        const double sum = std::accumulate(x.begin(), x.end(), 0.0), lambda = r.budgetMultiplier;
        EXPECT_LE(sum, D + 1e-9);
        EXPECT_GE(lambda, 0);
        if (sum < D - 1e-9) {
            EXPECT_EQ(lambda, 0);
        }
        for (std::size_t i = 0; i < n; ++i) {
            EXPECT_GE(x[i], 0);
            if (x[i] > 0)
                EXPECT_NEAR(g[i] + lambda, 0, 1e-7) << trial << " " << i;
            else
                EXPECT_GE(g[i] + lambda, -1e-7) << trial << " " << i;
        }
    }
}

TEST(SimplexQp, ASemiDefiniteHessianStillSolves) {
    // Two variables that only their sum matters for: the minimum is the budget split
    // somehow, with the objective at its floor.
    const std::vector<double> H = {1, 1, 1, 1}, f = {-3, -3};
    std::vector<double> x = {0.5, 0.5};
    const SimplexQpResult r = solveSimplexQp(H, f, 2, x);
    EXPECT_TRUE(r.optimal);
    EXPECT_NEAR(x[0] + x[1], 2, 1e-9); // unconstrained optimum sum 3 is beyond the budget
    EXPECT_NEAR(r.budgetMultiplier, 1, 1e-6);
}
