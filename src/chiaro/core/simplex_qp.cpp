#include "chiaro/core/simplex_qp.h"

#include "chiaro/core/error.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace chiaro {

namespace {

/// In-place Cholesky factor (lower, row-major, m x m) of the submatrix of H on `free`, with
/// `ridge` on the diagonal. False if it is not positive definite.
bool factor(const std::vector<double>& H, std::size_t n, const std::vector<int>& free, double ridge,
            std::vector<double>& Lf) {
    const std::size_t m = free.size();
    Lf.assign(m * m, 0.0);
    for (std::size_t i = 0; i < m; ++i) {
        for (std::size_t j = 0; j <= i; ++j) {
            double s = H[std::size_t(free[i]) * n + std::size_t(free[j])];
            if (i == j) s += ridge;
            for (std::size_t k = 0; k < j; ++k) s -= Lf[i * m + k] * Lf[j * m + k];
            if (i == j) {
                if (!(s > 0)) return false;
                Lf[i * m + i] = std::sqrt(s);
            } else {
                Lf[i * m + j] = s / Lf[j * m + j];
            }
        }
    }
    return true;
}

/// Solves (L L^T) z = b in place.
void cholSolve(const std::vector<double>& Lf, std::size_t m, std::vector<double>& b) {
    for (std::size_t i = 0; i < m; ++i) {
        double s = b[i];
        for (std::size_t k = 0; k < i; ++k) s -= Lf[i * m + k] * b[k];
        b[i] = s / Lf[i * m + i];
    }
    for (std::size_t i = m; i-- > 0;) {
        double s = b[i];
        for (std::size_t k = i + 1; k < m; ++k) s -= Lf[k * m + i] * b[k];
        b[i] = s / Lf[i * m + i];
    }
}

} // namespace

SimplexQpResult solveSimplexQp(const std::vector<double>& H, const std::vector<double>& f, double D,
                               std::vector<double>& x, int maxSteps) {
    const std::size_t n = f.size();
    if (H.size() != n * n || x.size() != n || !(D >= 0))
        throw Error("solveSimplexQp: inconsistent sizes or a negative budget");
    SimplexQpResult result;
    if (n == 0) {
        result.optimal = true;
        return result;
    }
    if (maxSteps <= 0) maxSteps = int(10 * n + 100);

    // A feasible start: clamp to >= 0 and scale into the budget.
    for (double& v : x) v = std::max(v, 0.0);
    double sum = std::accumulate(x.begin(), x.end(), 0.0);
    if (sum > D) {
        const double k = sum > 0 ? D / sum : 0.0;
        for (double& v : x) v *= k;
        sum = D;
    }
    double trace = 0, fScale = 0;
    for (std::size_t i = 0; i < n; ++i) {
        trace += H[i * n + i];
        fScale = std::max(fScale, std::fabs(f[i]));
    }
    const double ridge = 1e-12 * std::max(trace / double(n), 1e-300);
    const double budgetTol = 1e-12 * std::max(D, 1.0);

    std::vector<char> atBound(n);
    for (std::size_t i = 0; i < n; ++i) atBound[i] = x[i] == 0.0;
    bool budget = sum >= D - budgetTol;

    std::vector<int> freeIdx;
    std::vector<double> Lf, g(n), u, w, p(n);
    for (int step = 0; step < maxSteps; ++step) {
        result.steps = step + 1;
        // g = H x + f
        for (std::size_t i = 0; i < n; ++i) {
            double s = f[i];
            const double* row = &H[i * n];
            for (std::size_t j = 0; j < n; ++j) s += row[j] * x[j];
            g[i] = s;
        }
        freeIdx.clear();
        for (std::size_t i = 0; i < n; ++i)
            if (!atBound[i]) freeIdx.push_back(int(i));
        const std::size_t m = freeIdx.size();
        double lambda = 0;
        std::fill(p.begin(), p.end(), 0.0);
        if (m > 0) {
            double r = ridge;
            while (!factor(H, n, freeIdx, r, Lf)) r = r * 1e3 + 1e-300;
            u.resize(m);
            for (std::size_t k = 0; k < m; ++k) u[k] = g[std::size_t(freeIdx[k])];
            cholSolve(Lf, m, u);
            if (budget) {
                w.assign(m, 1.0);
                cholSolve(Lf, m, w);
                const double uw = std::accumulate(u.begin(), u.end(), 0.0);
                const double ww = std::accumulate(w.begin(), w.end(), 0.0);
                lambda = -uw / ww;
            }
            for (std::size_t k = 0; k < m; ++k)
                p[std::size_t(freeIdx[k])] = -u[k] - (budget ? lambda * w[k] : 0.0);
        }
        double pMax = 0, xMax = 0;
        for (std::size_t i = 0; i < n; ++i) {
            pMax = std::max(pMax, std::fabs(p[i]));
            xMax = std::max(xMax, std::fabs(x[i]));
        }
        if (pMax <= 1e-13 * std::max({xMax, D, 1e-300})) {
            // Stationary on the working set: check the multipliers.
            const double tol = 1e-11 * std::max(fScale, 1e-300);
            int worst = -1; // index of a bound, n for the budget
            double worstValue = -tol;
            for (std::size_t i = 0; i < n; ++i)
                if (atBound[i] && g[i] + lambda < worstValue)
                    worstValue = g[i] + lambda, worst = int(i);
            if (budget && lambda < worstValue) worstValue = lambda, worst = int(n);
            if (worst < 0) {
                result.optimal = true;
                result.budgetMultiplier = budget ? lambda : 0.0;
                return result;
            }
            if (worst == int(n))
                budget = false;
            else
                atBound[std::size_t(worst)] = 0;
            continue;
        }
        // Step as far as the constraints allow.
        double alpha = 1;
        int block = -1;
        for (std::size_t i = 0; i < n; ++i)
            if (!atBound[i] && p[i] < 0) {
                const double a = x[i] / -p[i];
                if (a < alpha) alpha = a, block = int(i);
            }
        const double pSum = std::accumulate(p.begin(), p.end(), 0.0);
        sum = std::accumulate(x.begin(), x.end(), 0.0);
        if (!budget && pSum > 0) {
            const double a = std::max(D - sum, 0.0) / pSum;
            if (a < alpha) alpha = a, block = int(n);
        }
        for (std::size_t i = 0; i < n; ++i)
            if (!atBound[i]) x[i] += alpha * p[i];
        if (block == int(n)) {
            budget = true;
        } else if (block >= 0) {
            atBound[std::size_t(block)] = 1;
            x[std::size_t(block)] = 0;
        }
    }
    return result;
}

} // namespace chiaro
