#include "ctamp/filter/lp_solver.h"

#include <algorithm>
#include <cmath>
#include <coin/ClpSimplex.hpp>
#include <coin/CoinPackedMatrix.hpp>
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

// Constructing a ClpSimplex builds CLP's message tables (CoinMessages: hundreds of strings),
// about 27 us of CPU here, as much as a few of the filter's small LPs; the search creates
// solvers at every step. So finished ClpSimplex objects go to a per-thread free list and are
// reloaded in place (loadProblem replaces the whole model; Rebuild resets the basis).
// (ClpSimplex(emptyMessages = true) would skip the tables but asserts inside CLP.)
constexpr std::size_t kMaxPooled = 64;
thread_local std::vector<std::unique_ptr<ClpSimplex>> t_simplex_pool;

// CLP draws from its model's random number generator (perturbation, tie-breaks) and that
// state survives loadProblem, so a reused ClpSimplex would solve a degenerate LP along another
// path than a new one, and the filter's bounds would depend on what the thread solved before
// (by the bound tolerance; reasoner/load_test found it). A reused one gets a new one's
// generator back.
const CoinThreadRandom& FreshGenerator() {
  static const CoinThreadRandom generator = ClpSimplex().mutableRandomNumberGenerator();
  return generator;
}

std::unique_ptr<ClpSimplex> TakeSimplex() {
  if (!t_simplex_pool.empty()) {
    std::unique_ptr<ClpSimplex> s = std::move(t_simplex_pool.back());
    t_simplex_pool.pop_back();
    s->mutableRandomNumberGenerator() = FreshGenerator();
    return s;
  }
  auto s = std::make_unique<ClpSimplex>();
  s->setLogLevel(0);
  s->messageHandler()->setLogLevel(0);
  return s;
}

void ReturnSimplex(std::unique_ptr<ClpSimplex> s) {
  if (s != nullptr && t_simplex_pool.size() < kMaxPooled) t_simplex_pool.push_back(std::move(s));
}

class ClpLpSolver final : public LpSolver {
 public:
  explicit ClpLpSolver(const ClpOptions& options) : options_(options) {}
  ~ClpLpSolver() override {
    ReleaseWorkAreas();
    ReturnSimplex(std::move(simplex_));
  }
  ClpLpSolver(const ClpLpSolver&) = delete;
  ClpLpSolver& operator=(const ClpLpSolver&) = delete;

  void Load(const LpModel& model) override {
    model_ = model;
    Rebuild(/*keep_basis=*/false);
  }

  void SetColumnBounds(int col, double lo, double hi) override {
    CTAMP_DEMAND(col >= 0 && col < model_.num_cols());
    model_.col_lo[col] = lo;
    model_.col_hi[col] = hi;
    if (!dirty_) simplex_->setColumnBounds(col, ToClp(lo), ToClp(hi));  // keeps work areas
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
    if (!warm_start) {
      ReleaseWorkAreas();
      simplex_->allSlackBasis(true);
    }
    // startFinishOptions 1: keep the work areas and the factorisation for the next solve;
    // 2: reuse that factorisation (same rows, only the objective or bounds changed).
    simplex_->primal(0, work_areas_kept_ ? 3 : 1);
    work_areas_kept_ = true;
    LpResult result;
    result.iterations = simplex_->numberIterations();
    if (simplex_->isProvenOptimal()) {
      result.status = LpStatus::kOptimal;
      const double* x = simplex_->primalColumnSolution();
      solution_.assign(x, x + model_.num_cols());
      // CLP's "proven optimal" is not a proof: on badly scaled rows (a plane coefficient of
      // 1e-15 next to ones of order 1) its primal simplex, started from the slack basis,
      // stopped at a vertex 3.8 above the minimum and called it optimal, and the filter
      // removed feasible values. The value reported is therefore the weak-duality bound of
      // CLP's row duals, which is valid for any duals; it equals the optimum when they are
      // right, and it is never tighter than the feasible point's value.
      const double sign = maximize ? -1.0 : 1.0;
      const double bound = DualBound(col, sign, simplex_->dualRowSolution());
      result.value = maximize ? std::max(solution_[col], -bound) : std::min(solution_[col], bound);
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
  // A lower bound on min sign * x[col] over the loaded model, from row multipliers y
  // (weak duality; hand-written because CLP offers no safe bound): for every x in the
  // polytope, sign * x[col] = (c - A^T y)^T x + y^T A x, and each term is bounded below by
  // the column or row bounds it meets. Any y gives a valid bound, so both signs of CLP's
  // duals are tried (its convention flips with the optimisation direction) and y = 0, the
  // column's own bound, is the fallback; the best of the three is returned. A multiplier
  // that meets an infinite row bound is dropped (set to zero), which keeps the bound valid.
  double DualBound(int col, double sign, const double* duals) const {
    const int n = model_.num_cols();
    auto column_part = [&](const std::vector<double>& reduced) {
      double sum = 0;
      for (int k = 0; k < n; ++k) {
        const double r = reduced[k];
        if (r == 0) continue;
        const double b = r > 0 ? model_.col_lo[k] : model_.col_hi[k];
        if (std::isinf(b)) return -std::numeric_limits<double>::infinity();
        sum += r * b;
      }
      return sum;
    };
    std::vector<double> reduced(n, 0.0);
    reduced[col] = sign;
    double best = column_part(reduced);  // y = 0
    if (duals == nullptr) return best;
    for (const double flip : {1.0, -1.0}) {
      std::fill(reduced.begin(), reduced.end(), 0.0);
      reduced[col] = sign;
      double row_part = 0;
      for (std::size_t i = 0; i < model_.rows.size(); ++i) {
        const LpRow& row = model_.rows[i];
        const double y = flip * duals[i];
        if (y == 0 || !std::isfinite(y)) continue;
        const double b = y > 0 ? row.lo : row.hi;
        if (std::isinf(b)) continue;  // y_i = 0 for this row
        row_part += y * b;
        for (const LpRow::Term& t : row.terms) reduced[t.col] -= y * t.coef;
      }
      best = std::max(best, row_part + column_part(reduced));
    }
    return best;
  }

  // Frees what startFinishOptions 1 kept, before the model changes under it.
  void ReleaseWorkAreas() {
    if (work_areas_kept_ && simplex_ != nullptr) simplex_->finish(0);
    work_areas_kept_ = false;
  }

  void Rebuild(bool keep_basis) {
    std::vector<unsigned char> status;
    const int n = model_.num_cols();
    const int m = static_cast<int>(model_.rows.size());
    if (keep_basis && simplex_ != nullptr && simplex_->statusArray() != nullptr &&
        simplex_->numberColumns() == n && simplex_->numberRows() == m) {
      status.assign(simplex_->statusArray(), simplex_->statusArray() + n + m);
    }
    // The row-ordered matrix in one piece (the same elements in the same order as appending
    // the rows one by one, without a CoinPackedVector and a resize per row).
    std::vector<CoinBigIndex> start(m + 1, 0);
    std::vector<int> length(m), index;
    std::vector<double> element;
    std::vector<double> row_lo(m), row_hi(m);
    for (int r = 0; r < m; ++r) {
      const LpRow& row = model_.rows[r];
      for (const LpRow::Term& t : row.terms) {
        CTAMP_DEMAND(t.col >= 0 && t.col < n);
        index.push_back(t.col);
        element.push_back(t.coef);
      }
      length[r] = static_cast<int>(row.terms.size());
      start[r + 1] = static_cast<CoinBigIndex>(index.size());
      row_lo[r] = ToClp(row.lo);
      row_hi[r] = ToClp(row.hi);
    }
    const CoinPackedMatrix matrix(/*colordered=*/false, /*minor=*/n, /*major=*/m,
                                  static_cast<CoinBigIndex>(index.size()), element.data(),
                                  index.data(), start.data(), length.data());
    std::vector<double> col_lo(n), col_hi(n), objective(n, 0.0);
    for (int c = 0; c < n; ++c) {
      col_lo[c] = ToClp(model_.col_lo[c]);
      col_hi[c] = ToClp(model_.col_hi[c]);
    }
    ReleaseWorkAreas();
    if (simplex_ == nullptr) simplex_ = TakeSimplex();
    simplex_->setMaximumIterations(options_.max_iterations);
    simplex_->loadProblem(matrix, col_lo.data(), col_hi.data(), objective.data(), row_lo.data(),
                          row_hi.data());
    if (!status.empty()) {
      simplex_->copyinStatus(status.data());
    } else {
      simplex_->allSlackBasis(true);  // nothing of a previous model survives a Load
    }
    objective_col_ = -1;
    dirty_ = false;
  }

  ClpOptions options_;
  LpModel model_;
  std::unique_ptr<ClpSimplex> simplex_;
  std::vector<double> solution_;
  int objective_col_ = -1;
  bool dirty_ = false;
  bool work_areas_kept_ = false;
};

}  // namespace

std::unique_ptr<LpSolver> MakeClpLpSolver(const ClpOptions& options) {
  CTAMP_DEMAND(options.max_iterations > 0);
  return std::make_unique<ClpLpSolver>(options);
}

}  // namespace ctamp
