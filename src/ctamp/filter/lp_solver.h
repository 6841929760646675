#pragma once

// The small LP backend the filter uses (docs/ARCHITECTURE.md: small backend interfaces with a fake
// each). One LpSolver holds one linear program  row_lo <= A x <= row_hi, col_lo <= x <= col_hi  and
// minimises or maximises one column at a time, starting from the basis the previous solve
// left behind (warm start). ClpLpSolver (COIN-OR CLP) is the implementation; tests wrap it in
// counting or scripted fakes.

#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace ctamp {

/// One row  lo <= sum coef * x[col] <= hi  (lo == hi for an equality; +-infinity allowed).
struct LpRow {
  struct Term {
    int col;
    double coef;
  };
  std::vector<Term> terms;
  double lo = 0;
  double hi = 0;
};

/// A linear program without objective: column bounds and rows.
struct LpModel {
  std::vector<double> col_lo;  ///< one per column; -infinity allowed
  std::vector<double> col_hi;  ///< one per column; +infinity allowed
  std::vector<LpRow> rows;

  int num_cols() const { return static_cast<int>(col_lo.size()); }
};

/// Outcome of one solve. Only kInfeasible is a proof (CLP proved primal infeasibility);
/// kUnbounded and kFailed (iteration limit, numerical trouble) prove nothing.
enum class LpStatus { kOptimal, kInfeasible, kUnbounded, kFailed };

/// Result of LpSolver::Optimize.
struct LpResult {
  LpStatus status = LpStatus::kFailed;
  /// kOptimal only: a bound on the column's optimum that is valid even when the simplex
  /// stopped early (the weak-duality bound of the returned duals, never tighter than the
  /// returned point's value); it equals the optimum up to the dual feasibility tolerance.
  double value = 0;
  int iterations = 0;  ///< simplex iterations of this solve
};

/// An LP backend that keeps one model and its basis between solves.
class LpSolver {
 public:
  virtual ~LpSolver() = default;
  /// Replaces the model and forgets the basis.
  virtual void Load(const LpModel& model) = 0;
  /// Changes the bounds of column `col` of the loaded model; keeps the basis.
  virtual void SetColumnBounds(int col, double lo, double hi) = 0;
  /// Replaces row `row` of the loaded model (coefficients and bounds); keeps the basis.
  virtual void SetRow(int row, const LpRow& data) = 0;
  /// Minimises (maximize false) or maximises column `col`. With `warm_start` the simplex
  /// starts from the last basis, otherwise from the slack basis.
  virtual LpResult Optimize(int col, bool maximize, bool warm_start) = 0;
  /// The primal solution of the last Optimize that returned kOptimal (one value per column).
  virtual std::span<const double> Solution() const = 0;
};

/// Makes a new LpSolver; FilterOptions holds one so tests can substitute fakes.
using LpSolverFactory = std::function<std::unique_ptr<LpSolver>()>;

/// Settings of the CLP backend.
struct ClpOptions {
  /// Simplex iteration limit per solve; reaching it gives LpStatus::kFailed.
  int max_iterations = 10000;
};

/// The COIN-OR CLP implementation (ClpSimplex, primal simplex, log level 0).
std::unique_ptr<LpSolver> MakeClpLpSolver(const ClpOptions& options = {});

}  // namespace ctamp
