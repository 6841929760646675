#include "ctamp/filter/lp_solver.h"

#include <coin/ClpSimplex.hpp>
#include <coin/CoinPackedMatrix.hpp>
#include <coin/CoinPackedVector.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

// CLP treats |bound| >= 1e30 as infinite; std::numeric_limits infinity is mapped onto its
// own constant so nothing depends on how CLP handles IEEE infinity.
double ToClp(double v) {
  if (v == std::numeric_limits<double>::infinity()) return COIN_DBL_MAX;
  if (v == -std::numeric_limits<double>::infinity()) return -COIN_DBL_MAX;
  return v;
}

class ClpLpSolver final : public LpSolver {
 public:
  explicit ClpLpSolver(const ClpOptions& options) : options_(options) {}

  void Load(const LpModel& model) override {
    model_ = model;
    Rebuild(/*keep_basis=*/false);
  }

  void SetColumnBounds(int col, double lo, double hi) override {
    CTAMP_DEMAND(col >= 0 && col < model_.num_cols());
    model_.col_lo[col] = lo;
    model_.col_hi[col] = hi;
    if (!dirty_) simplex_->setColumnBounds(col, ToClp(lo), ToClp(hi));
  }

  void SetRow(int row, const LpRow& data) override {
    CTAMP_DEMAND(row >= 0 && row < static_cast<int>(model_.rows.size()));
    model_.rows[row] = data;
    // CLP keeps row-wise copies and factorisations of the matrix; rebuilding the (small)
    // model before the next solve and copying the basis status back in is the safe way to
    // change coefficients while keeping the warm start.
    dirty_ = true;
  }

  LpResult Optimize(int col, bool maximize, bool warm_start) override {
    CTAMP_DEMAND(col >= 0 && col < model_.num_cols());
    if (dirty_) Rebuild(/*keep_basis=*/true);
    if (objective_col_ >= 0) simplex_->setObjectiveCoefficient(objective_col_, 0.0);
    simplex_->setObjectiveCoefficient(col, 1.0);
    objective_col_ = col;
    simplex_->setOptimizationDirection(maximize ? -1.0 : 1.0);
    if (!warm_start) simplex_->allSlackBasis(true);
    simplex_->primal();
    LpResult result;
    result.iterations = simplex_->numberIterations();
    if (simplex_->isProvenOptimal()) {
      result.status = LpStatus::kOptimal;
      const double* x = simplex_->primalColumnSolution();
      solution_.assign(x, x + model_.num_cols());
      result.value = solution_[col];
    } else if (simplex_->isProvenPrimalInfeasible()) {
      result.status = LpStatus::kInfeasible;
    } else if (simplex_->isProvenDualInfeasible()) {
      result.status = LpStatus::kUnbounded;
    } else {
      result.status = LpStatus::kFailed;
    }
    return result;
  }

  std::span<const double> Solution() const override { return solution_; }

 private:
  void Rebuild(bool keep_basis) {
    std::vector<unsigned char> status;
    const int n = model_.num_cols();
    const int m = static_cast<int>(model_.rows.size());
    if (keep_basis && simplex_->statusArray() != nullptr &&
        simplex_->numberColumns() == n && simplex_->numberRows() == m) {
      status.assign(simplex_->statusArray(), simplex_->statusArray() + n + m);
    }
    CoinPackedMatrix matrix(/*colordered=*/false, 0.0, 0.0);
    matrix.setDimensions(0, n);
    std::vector<double> row_lo(m), row_hi(m);
    for (int r = 0; r < m; ++r) {
      const LpRow& row = model_.rows[r];
      CoinPackedVector v;
      for (const LpRow::Term& t : row.terms) {
        CTAMP_DEMAND(t.col >= 0 && t.col < n);
        v.insert(t.col, t.coef);
      }
      matrix.appendRow(v);
      row_lo[r] = ToClp(row.lo);
      row_hi[r] = ToClp(row.hi);
    }
    std::vector<double> col_lo(n), col_hi(n), objective(n, 0.0);
    for (int c = 0; c < n; ++c) {
      col_lo[c] = ToClp(model_.col_lo[c]);
      col_hi[c] = ToClp(model_.col_hi[c]);
    }
    simplex_ = std::make_unique<ClpSimplex>();
    simplex_->setLogLevel(0);
    simplex_->messageHandler()->setLogLevel(0);
    simplex_->setMaximumIterations(options_.max_iterations);
    simplex_->loadProblem(matrix, col_lo.data(), col_hi.data(), objective.data(), row_lo.data(),
                         row_hi.data());
    if (!status.empty()) simplex_->copyinStatus(status.data());
    objective_col_ = -1;
    dirty_ = false;
  }

  ClpOptions options_;
  LpModel model_;
  std::unique_ptr<ClpSimplex> simplex_ = std::make_unique<ClpSimplex>();
  std::vector<double> solution_;
  int objective_col_ = -1;
  bool dirty_ = false;
};

}  // namespace

std::unique_ptr<LpSolver> MakeClpLpSolver(const ClpOptions& options) {
  CTAMP_DEMAND(options.max_iterations > 0);
  return std::make_unique<ClpLpSolver>(options);
}

}  // namespace ctamp
