#pragma once
// A convex quadratic programme over the "budget simplex":
//
//   minimise  1/2 x^T H x + f^T x    subject to  x_i >= 0,  sum_i x_i <= D
//
// with H symmetric positive semi-definite, n up to a few hundred (the tone curve of
// Mantiuk 2008: each x_i a step of the curve, D the display's dynamic range).
//
// Method: the primal active-set method (Nocedal & Wright, Numerical Optimization, 2nd ed.,
// algorithm 16.3). The working set holds the bounds x_i = 0 that are kept and, perhaps, the
// budget sum x = D; each step solves the equality-constrained problem on the free variables
// F by Cholesky of H_FF (a ridge of 1e-12 tr H / n keeps a semi-definite H solvable):
//   p = -H_FF^-1 (g_F + lambda 1),   lambda = -(1^T H_FF^-1 g_F) / (1^T H_FF^-1 1) if the budget
//   is held (else 0), g = H x + f;
// a blocking constraint is added, or, at p = 0, the constraint whose multiplier is most
// negative (mu_i = g_i + lambda for a bound, lambda for the budget) is dropped. The result is
// the exact optimum, to rounding; warm starts (the previous x) make repeated solves of slowly
// changing problems take a few steps.
#include <cstddef>
#include <vector>

namespace chiaro {

struct SimplexQpResult {
    int steps = 0;               ///< active-set steps
    bool optimal = false;        ///< the KKT conditions hold (else the step limit was reached)
    double budgetMultiplier = 0; ///< lambda: the objective's rate of change per unit of D
};

/// Solves the programme above; `x` (size n) holds the start, projected onto the feasible
/// set if it is outside, and receives the solution. H is n x n, row-major.
SimplexQpResult solveSimplexQp(const std::vector<double>& H, const std::vector<double>& f, double D,
                               std::vector<double>& x, int maxSteps = 0);

} // namespace chiaro
