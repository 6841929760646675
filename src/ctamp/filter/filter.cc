#include "ctamp/filter/filter.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Interval {
  double lo;
  double hi;
};

// a * x for an interval x (0 * inf is 0: a zero coefficient removes the term).
Interval Scale(Interval x, double a) {
  if (a == 0) return {0, 0};
  return a > 0 ? Interval{a * x.lo, a * x.hi} : Interval{a * x.hi, a * x.lo};
}
Interval Add(Interval x, Interval y) { return {x.lo + y.lo, x.hi + y.hi}; }

bool SameInterval(double a_lo, double a_hi, double b_lo, double b_hi, double tol) {
  auto same = [tol](double a, double b) {
    if (std::isinf(a) || std::isinf(b)) return a == b;
    return std::abs(a - b) <= tol;
  };
  return same(a_lo, b_lo) && same(a_hi, b_hi);
}

// A row lo <= sum coef * v[var] <= hi over the network's variables. Its label is made only
// for a message (Filter::Label): formatting one per row and call cost more than the rows.
struct Row {
  std::vector<LinearRow::Term> terms;
  double lo = -kInf;
  double hi = kInf;
};

// v = alpha * v_root + [beta_lo, beta_hi]: how presolve expresses a variable.
struct Affine {
  int root;
  double alpha;
  Interval beta;
};

// A row of the reduced system, over root variables.
struct ReducedRow {
  std::vector<LinearRow::Term> terms;  // var = root variable index
  double lo;
  double hi;
  int source;  // index into Filter::rows_
};

// The LP solver of one set of dirty components (solved together), kept across the passes of
// one FilterDomain call and reused while the same columns and rows come back.
struct ComponentLp {
  std::unique_ptr<LpSolver> solver;
  std::vector<int> cols;         // root variables, local column order
  std::vector<int> row_sources;  // Filter::rows_ indices, local row order
  std::vector<LpRow> rows;       // as loaded
};

// A component a call left at its fixpoint: its reduced rows and resulting column bounds.
struct CacheEntry {
  std::uint64_t key = 0;
  std::vector<int> cols;
  std::vector<ReducedRow> rows;
  std::vector<double> lo, hi;
};

std::uint64_t ComponentKey(const std::vector<int>& cols, const std::vector<ReducedRow>& rows,
                           const std::vector<int>& which) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over column ids and row sources
  auto mix = [&h](std::uint64_t v) {
    h ^= v;
    h *= 1099511628211ull;
  };
  for (int c : cols) mix(static_cast<std::uint64_t>(c));
  mix(0xffffffffull);
  for (int r : which) mix(static_cast<std::uint64_t>(rows[r].source));
  return h;
}

}  // namespace

struct FilterCache::Impl {
  std::size_t capacity = 512;
  std::size_t num_vars = static_cast<std::size_t>(-1);
  std::deque<CacheEntry> entries;
};

FilterCache::FilterCache(std::size_t capacity) : impl_(std::make_unique<Impl>()) {
  if (capacity < 1) throw InputError("FilterCache", 0, "capacity", "must be >= 1");
  impl_->capacity = capacity;
}
FilterCache::~FilterCache() = default;
void FilterCache::Clear() { impl_->entries.clear(); }
std::size_t FilterCache::size() const { return impl_->entries.size(); }

namespace {

// One FilterDomain call. Holds the rows (linear rows plus two C_K rows per kinematic
// constraint), the presolve state of the current pass and the component solvers.
class Filter {
 public:
  Filter(const ConstraintNetwork& network, const KinematicBounds& bounds,
         const FilterOptions& options, FilterSummary* summary, Domain* domain,
         FilterCache::Impl* cache)
      : network_(network),
        bounds_(bounds),
        options_(options),
        summary_(*summary),
        d_(*domain),
        n_(static_cast<int>(network.variables.size())),
        cache_(cache) {
    const LpSolverFactory default_factory = [max_it = options.lp_max_iterations] {
      return MakeClpLpSolver({.max_iterations = max_it});
    };
    factory_ = options.make_lp_solver ? options.make_lp_solver : default_factory;
    rows_.reserve(network.rows.size() + 2 * network.kinematic.size());
    for (const LinearRow& r : network.rows) {
      for (const LinearRow::Term& t : r.terms) {
        CTAMP_DEMAND_MSG(t.var >= 0 && t.var < n_, "row " + r.label + " has a bad variable");
      }
      rows_.push_back(Row{.terms = r.terms, .lo = r.lo, .hi = r.hi});
    }
    num_linear_rows_ = static_cast<int>(rows_.size());
    for (const KinematicConstraint& k : network.kinematic) {
      for (int v : k.vars) CTAMP_DEMAND(v >= 0 && v < n_);
      // All four terms are kept, even zero ones, so the row's sparsity never changes.
      for (int side = 0; side < 2; ++side) {
        rows_.push_back(
            Row{.terms = {{k.vars[3], 1.0}, {k.vars[0], 0.0}, {k.vars[1], 0.0}, {k.vars[2], 0.0}},
                .lo = -kInf,
                .hi = kInf});
      }
    }
    kin_boxes_.resize(network.kinematic.size());
    kin_valid_.assign(network.kinematic.size(), false);
  }

  // Alg. 1. Returns false when the domain is proved empty (message_ says why).
  bool Run() {
    const double tol = options_.bound_tolerance;
    for (int pass = 1; pass <= options_.max_passes; ++pass) {
      const Domain before = d_;
      row_changed_.assign(rows_.size(), pass == 1);
      bool kin_changed = false;
      if (!UpdateKinematicConstraints(&kin_changed)) return false;
      if (pass > 1 && options_.stop_when_kinematics_unchanged && !kin_changed) break;
      ++summary_.passes;
      if (options_.propagate) {
        const auto start = Clock::now();
        for (int round = 0; round < options_.propagation_rounds; ++round) {
          if (!Propagate()) return false;
          bool more = false;
          if (!UpdateKinematicConstraints(&more)) return false;
          if (!more) break;
        }
        summary_.propagation_time_s += SecondsSince(start);
      }
      {
        const auto start = Clock::now();
        const bool ok = Presolve();
        summary_.propagation_time_s += SecondsSince(start);
        if (!ok) return false;
      }
      if (!SolveComponents(pass, before)) return false;
      if (!MapBack()) return false;
      if (Dist(before, d_, tol) <= options_.epsilon) break;
    }
    return true;
  }

  const std::string& message() const { return message_; }

 private:
  const std::string& Name(int var) const { return network_.variables[var].name; }

  // The label of row r of rows_: the network's for a linear row, "C_K(action) pair lower"
  // or "upper" for a kinematic constraint's.
  std::string Label(int r) const {
    if (r < num_linear_rows_) return network_.rows[r].label;
    const int k = (r - num_linear_rows_) / 2;
    const KinematicConstraint& kc = network_.kinematic[k];
    return fmt::format("C_K({}) {} {}", kc.action, kc.pair,
                       (r - num_linear_rows_) % 2 == 0 ? "lower" : "upper");
  }

  // Alg. 1 line 5: re-linearise every kinematic constraint whose TCP box changed.
  bool UpdateKinematicConstraints(bool* changed) {
    for (std::size_t k = 0; k < network_.kinematic.size(); ++k) {
      const KinematicConstraint& kc = network_.kinematic[k];
      Box3 box;
      for (int a = 0; a < 3; ++a) {
        box.lo[a] = d_.lo[kc.vars[a]];
        box.hi[a] = d_.hi[kc.vars[a]];
      }
      if (kin_valid_[k] && box.lo == kin_boxes_[k].lo && box.hi == kin_boxes_[k].hi) continue;
      const auto start = Clock::now();
      const LinearBounds lb = bounds_.Linearize(kc.arm, kc.pair, box);
      summary_.linearize_time_s += SecondsSince(start);
      ++summary_.linearize_calls;
      kin_boxes_[k] = box;
      kin_valid_[k] = true;
      if (!lb.feasible) {
        message_ = fmt::format(
            "kinematic constraint C_K({}) {}: no reachable cell in the TCP box "
            "[{:.4g}, {:.4g}] x [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}]",
            kc.action, kc.pair, box.lo.x(), box.hi.x(), box.lo.y(), box.hi.y(), box.lo.z(),
            box.hi.z());
        return false;
      }
      CTAMP_DEMAND_MSG(lb.n_lo.allFinite() && lb.n_hi.allFinite() && std::isfinite(lb.m_lo) &&
                           std::isfinite(lb.m_hi),
                       "Linearize returned a non-finite plane");
      // n_lo . r + m_lo <= gamma   <=>   gamma - n_lo . r >= m_lo  (and likewise for hi).
      // All four terms are kept, even zero ones, so the row's sparsity never changes.
      // The rows were made with these four terms (the constructor); only their
      // coefficients and range change, in place.
      const int base = num_linear_rows_ + 2 * static_cast<int>(k);
      for (int side = 0; side < 2; ++side) {
        const Eigen::Vector3d& n = side == 0 ? lb.n_lo : lb.n_hi;
        const double lo = side == 0 ? lb.m_lo : -kInf;
        const double hi = side == 0 ? kInf : lb.m_hi;
        Row& row = rows_[base + side];
        const bool was_set = row.lo != -kInf || row.hi != kInf;
        const double coef[3] = {-n.x(), -n.y(), -n.z()};
        bool same = was_set && row.lo == lo && row.hi == hi;
        for (int a = 0; a < 3 && same; ++a) same = row.terms[1 + a].coef == coef[a];
        if (!same) {
          for (int a = 0; a < 3; ++a) row.terms[1 + a].coef = coef[a];
          row.lo = lo;
          row.hi = hi;
          row_changed_[base + side] = true;
          *changed = true;
        }
      }
    }
    return true;
  }

  // Tightens [*lo, *hi] with the derived interval `x` widened by the tolerance. Returns
  // false when the result is empty by more than the tolerance (sets message_).
  bool Tighten(int var, Interval x, double* lo, double* hi) {
    const double tol = options_.bound_tolerance;
    if (x.lo - tol > *lo) *lo = x.lo - tol;
    if (x.hi + tol < *hi) *hi = x.hi + tol;
    if (*lo > *hi) {
      if (*lo - *hi > tol) {
        message_ = fmt::format("the bounds of {} cross: [{:.9g}, {:.9g}]", Name(var), *lo, *hi);
        return false;
      }
      std::swap(*lo, *hi);  // within tolerance: keep the union, not the (empty) intersection
    }
    return true;
  }

  // Trick (1): activity-based bound propagation, a few sweeps over all rows.
  bool Propagate() {
    std::vector<char> was_fixed(n_);
    for (int i = 0; i < n_; ++i) was_fixed[i] = d_.hi[i] - d_.lo[i] <= options_.fixed_width;
    for (int sweep = 0; sweep < options_.propagation_sweeps; ++sweep) {
      bool any = false;
      for (const Row& row : rows_) {
        if (row.terms.empty()) continue;
        // Activity bounds with the number of infinite contributions.
        double min_act = 0, max_act = 0;
        int min_inf = 0, max_inf = 0;
        for (const LinearRow::Term& t : row.terms) {
          if (t.coef == 0) continue;
          const Interval c = Scale({d_.lo[t.var], d_.hi[t.var]}, t.coef);
          if (std::isinf(c.lo))
            ++min_inf;
          else
            min_act += c.lo;
          if (std::isinf(c.hi))
            ++max_inf;
          else
            max_act += c.hi;
        }
        for (const LinearRow::Term& t : row.terms) {
          if (t.coef == 0) continue;
          const Interval c = Scale({d_.lo[t.var], d_.hi[t.var]}, t.coef);
          // Activity of the other terms.
          const double rest_min = std::isinf(c.lo) ? (min_inf > 1 ? -kInf : min_act)
                                                   : (min_inf > 0 ? -kInf : min_act - c.lo);
          const double rest_max = std::isinf(c.hi) ? (max_inf > 1 ? kInf : max_act)
                                                   : (max_inf > 0 ? kInf : max_act - c.hi);
          // coef * v in [row.lo - rest_max, row.hi - rest_min].
          const Interval term{row.lo - rest_max, row.hi - rest_min};
          if (std::isinf(term.lo) && std::isinf(term.hi)) continue;
          const Interval v = Scale(term, 1.0 / t.coef);
          double lo = d_.lo[t.var], hi = d_.hi[t.var];
          const double width = hi - lo;
          const double min_gain = std::isfinite(width) ? 1e-9 + 1e-4 * width : 0.0;
          double new_lo = lo, new_hi = hi;
          if (!Tighten(t.var, v, &new_lo, &new_hi)) {
            message_ = "propagation over " + Label(static_cast<int>(&row - rows_.data())) + ": " +
                       message_;
            return false;
          }
          if (new_lo > lo + min_gain || (std::isinf(lo) && std::isfinite(new_lo))) {
            d_.lo[t.var] = new_lo;
            any = true;
          }
          if (new_hi < hi - min_gain || (std::isinf(hi) && std::isfinite(new_hi))) {
            d_.hi[t.var] = new_hi;
            any = true;
          }
          if (d_.lo[t.var] > d_.hi[t.var]) std::swap(d_.lo[t.var], d_.hi[t.var]);
        }
      }
      if (!any) break;
    }
    for (int i = 0; i < n_; ++i) {
      if (!was_fixed[i] && d_.hi[i] - d_.lo[i] <= options_.fixed_width) {
        ++summary_.propagation_fixed;
      }
    }
    return true;
  }

  Affine Find(int var) {
    if (parent_[var] == var) return {var, 1.0, {0, 0}};
    const Affine p = Find(parent_[var]);
    // v = alpha * v_parent + beta,  v_parent = p.alpha * root + p.beta.
    const double a = alpha_[var];
    alpha_[var] = a * p.alpha;
    beta_[var] = Add(Scale(p.beta, a), beta_[var]);
    parent_[var] = p.root;
    return {p.root, alpha_[var], beta_[var]};
  }

  bool IsConstant(int root) const { return is_const_[root] != 0; }
  bool IsFixedRoot(int root) const {
    return root_hi_[root] - root_lo_[root] <= options_.fixed_width;
  }

  bool TightenRoot(int root, Interval x) {
    if (!Tighten(root, x, &root_lo_[root], &root_hi_[root])) return false;
    if (options_.eliminate_fixed && !is_const_[root] && IsFixedRoot(root)) is_const_[root] = 1;
    return true;
  }

  // The row in root variables: terms (merged per root) and the remaining range.
  ReducedRow Substitute(int source) {
    const Row& row = rows_[source];
    ReducedRow out{.terms = {}, .lo = row.lo, .hi = row.hi, .source = source};
    Interval constant{0, 0};
    for (const LinearRow::Term& t : row.terms) {
      if (t.coef == 0) continue;
      const Affine f = Find(t.var);
      if (IsConstant(f.root)) {
        const Interval value = Add(Scale({root_lo_[f.root], root_hi_[f.root]}, f.alpha), f.beta);
        constant = Add(constant, Scale(value, t.coef));
        continue;
      }
      constant = Add(constant, Scale(f.beta, t.coef));
      const double c = t.coef * f.alpha;
      auto it = std::find_if(out.terms.begin(), out.terms.end(),
                             [&](const LinearRow::Term& x) { return x.var == f.root; });
      if (it == out.terms.end()) {
        out.terms.push_back({f.root, c});
      } else {
        it->coef += c;
      }
    }
    // Terms that cancelled (v_a - v_a after substitution) leave the row.
    std::erase_if(out.terms, [](const LinearRow::Term& t) { return t.coef == 0; });
    out.lo = row.lo - constant.hi;
    out.hi = row.hi - constant.lo;
    return out;
  }

  // Tricks (2) and (3): fixed-variable elimination, singleton rows, equality substitution.
  bool Presolve() {
    parent_.resize(n_);
    std::iota(parent_.begin(), parent_.end(), 0);
    alpha_.assign(n_, 1.0);
    beta_.assign(n_, Interval{0, 0});
    root_lo_ = d_.lo;
    root_hi_ = d_.hi;
    is_const_.assign(n_, 0);
    reduced_.clear();
    const double tol = options_.bound_tolerance;
    if (options_.eliminate_fixed) {
      for (int i = 0; i < n_; ++i) {
        if (IsFixedRoot(i)) {
          is_const_[i] = 1;
          ++summary_.eliminated_fixed;
        }
      }
    }
    std::vector<int> active(rows_.size());
    std::iota(active.begin(), active.end(), 0);
    std::erase_if(active, [this](int r) { return rows_[r].terms.empty(); });
    if (options_.eliminate_fixed || options_.substitute_equalities) {
      for (int round = 0; round < 20; ++round) {
        bool changed = false;
        std::vector<int> keep;
        keep.reserve(active.size());
        for (int r : active) {
          const ReducedRow s = Substitute(r);
          if (s.terms.empty()) {
            if (s.lo > tol || s.hi < -tol) {
              message_ =
                  fmt::format("{} is violated by the fixed variables (range [{:.9g}, {:.9g}])",
                              Label(r), s.lo, s.hi);
              return false;
            }
            changed = true;
            continue;
          }
          if (options_.substitute_equalities && s.terms.size() == 1) {
            const LinearRow::Term& t = s.terms[0];
            if (!TightenRoot(t.var, Scale({s.lo, s.hi}, 1.0 / t.coef))) {
              message_ = Label(r) + ": " + message_;
              return false;
            }
            changed = true;
            continue;
          }
          if (options_.substitute_equalities && s.terms.size() == 2 && std::isfinite(s.lo) &&
              std::isfinite(s.hi) && s.hi - s.lo <= options_.equality_width) {
            // c_a v_a + c_b v_b in [lo, hi]  =>  v_b = -(c_a / c_b) v_a + [lo, hi] / c_b.
            // The later variable is expressed in the earlier one.
            LinearRow::Term a = s.terms[0], b = s.terms[1];
            if (a.var > b.var) std::swap(a, b);
            const double alpha = -a.coef / b.coef;
            const Interval beta = Scale({s.lo, s.hi}, 1.0 / b.coef);
            // v_b's bounds restrict v_a: alpha v_a in [lo_b - beta_hi, hi_b - beta_lo].
            const Interval implied =
                Scale({root_lo_[b.var] - beta.hi, root_hi_[b.var] - beta.lo}, 1.0 / alpha);
            parent_[b.var] = a.var;
            alpha_[b.var] = alpha;
            beta_[b.var] = beta;
            ++summary_.eliminated_equalities;
            if (!TightenRoot(a.var, implied)) {
              message_ = Label(r) + ": " + message_;
              return false;
            }
            changed = true;
            continue;
          }
          keep.push_back(r);
        }
        active = std::move(keep);
        if (!changed) break;
      }
    }
    for (int r : active) {
      ReducedRow s = Substitute(r);
      if (!s.terms.empty()) reduced_.push_back(std::move(s));
    }
    return true;
  }

  // Tricks (4), (5), (6): OBBT per independent component of the reduced system.
  bool SolveComponents(int pass, const Domain& before) {
    const double dirty_tol = 10 * options_.bound_tolerance + 1e-12;
    // Union-find over root variables, connected by rows through non-fixed variables.
    std::vector<int> comp(n_);
    std::iota(comp.begin(), comp.end(), 0);
    auto find = [&comp](int x) {
      while (comp[x] != x) x = comp[x] = comp[comp[x]];
      return x;
    };
    auto unite = [&](int a, int b) { comp[find(a)] = find(b); };
    std::vector<char> is_col(n_, 0);  // non-constant root
    for (int i = 0; i < n_; ++i) is_col[i] = parent_[i] == i && !is_const_[i];
    int first_col = -1;
    for (int i = 0; i < n_; ++i) {
      if (!is_col[i]) continue;
      if (first_col < 0) first_col = i;
      if (!options_.split_components) unite(i, first_col);
    }
    for (const ReducedRow& row : reduced_) {
      int anchor = -1;
      for (const LinearRow::Term& t : row.terms) {
        if (IsFixedRoot(t.var)) continue;
        if (anchor < 0)
          anchor = t.var;
        else
          unite(t.var, anchor);
      }
      if (anchor < 0) {  // a row over fixed columns only (eliminate_fixed off)
        for (const LinearRow::Term& t : row.terms) unite(t.var, row.terms[0].var);
      }
    }
    // Group rows and columns per component.
    std::vector<std::vector<int>> comp_rows(n_), comp_cols(n_);
    for (int r = 0; r < static_cast<int>(reduced_.size()); ++r) {
      const ReducedRow& row = reduced_[r];
      int anchor = row.terms[0].var;
      for (const LinearRow::Term& t : row.terms) {
        if (!IsFixedRoot(t.var)) {
          anchor = t.var;
          break;
        }
      }
      comp_rows[find(anchor)].push_back(r);
    }
    for (int i = 0; i < n_; ++i) {
      if (is_col[i] && (!IsFixedRoot(i) || !options_.split_components)) {
        comp_cols[find(i)].push_back(i);
      }
    }
    // Which original variables hang on each root (for the dirty test).
    std::vector<std::vector<int>> members(n_);
    for (int i = 0; i < n_; ++i) members[Find(i).root].push_back(i);

    // The dirty components are solved together, as one block-diagonal LP: an optimal vertex
    // then certifies bounds (trick 6) in every block at once, which saves more LPs than
    // separate, smaller models would (measured, docs/filtering.md).
    std::vector<int> lp_cols, lp_rows;
    std::vector<std::pair<std::vector<int>, std::vector<int>>> solved;  // (cols, rows) each
    for (int c = 0; c < n_; ++c) {
      if (comp_rows[c].empty()) {
        // No row: the columns' bounds are already exact.
        summary_.lp_skipped_fixed += 2 * static_cast<int>(comp_cols[c].size());
        continue;
      }
      // Local columns: the component's own, then fixed ones its rows mention.
      std::vector<int> cols = comp_cols[c];
      for (int r : comp_rows[c]) {
        for (const LinearRow::Term& t : reduced_[r].terms) {
          if (std::find(cols.begin(), cols.end(), t.var) == cols.end()) cols.push_back(t.var);
        }
      }
      bool dirty = pass == 1 || !options_.split_components;
      for (std::size_t k = 0; k < comp_rows[c].size() && !dirty; ++k) {
        dirty = row_changed_[reduced_[comp_rows[c][k]].source] != 0;
      }
      for (std::size_t k = 0; k < cols.size() && !dirty; ++k) {
        for (int v : members[cols[k]]) {
          if (!SameInterval(d_.lo[v], d_.hi[v], before.lo[v], before.hi[v], dirty_tol)) {
            dirty = true;
            break;
          }
        }
      }
      if (!dirty) {
        ++summary_.components_skipped;
        continue;
      }
      if (cache_ != nullptr && InCache(cols, comp_rows[c], dirty_tol)) {
        ++summary_.components_cached;
        continue;
      }
      ++summary_.components_solved;
      solved.push_back({std::move(cols), comp_rows[c]});
      for (int v : solved.back().first) {
        if (std::find(lp_cols.begin(), lp_cols.end(), v) == lp_cols.end()) lp_cols.push_back(v);
      }
      lp_rows.insert(lp_rows.end(), comp_rows[c].begin(), comp_rows[c].end());
    }
    if (lp_rows.empty()) return true;
    const int failures_before = summary_.lp_failures;
    if (!SolveComponent(lp_cols, lp_rows)) return false;
    if (cache_ != nullptr && summary_.lp_failures == failures_before) {
      for (auto& [cols, rows] : solved) Remember(std::move(cols), rows);
    }
    return true;
  }

  bool InCache(const std::vector<int>& cols, const std::vector<int>& rows, double tol) const {
    const std::uint64_t key = ComponentKey(cols, reduced_, rows);
    for (const CacheEntry& e : cache_->entries) {
      if (e.key != key || e.cols != cols || e.rows.size() != rows.size()) continue;
      bool same = true;
      for (std::size_t j = 0; j < cols.size() && same; ++j) {
        same = SameInterval(root_lo_[cols[j]], root_hi_[cols[j]], e.lo[j], e.hi[j], tol);
      }
      for (std::size_t r = 0; r < rows.size() && same; ++r) {
        const ReducedRow& a = reduced_[rows[r]];
        const ReducedRow& b = e.rows[r];
        same = a.source == b.source && a.terms.size() == b.terms.size() &&
               SameInterval(a.lo, a.hi, b.lo, b.hi, tol);
        for (std::size_t t = 0; t < a.terms.size() && same; ++t) {
          same = a.terms[t].var == b.terms[t].var && a.terms[t].coef == b.terms[t].coef;
        }
      }
      if (same) return true;
    }
    return false;
  }

  void Remember(std::vector<int> cols, const std::vector<int>& rows) {
    if (InCache(cols, rows, 0.0)) return;  // the same fixpoint again
    CacheEntry e;
    e.key = ComponentKey(cols, reduced_, rows);
    for (int r : rows) e.rows.push_back(reduced_[r]);
    for (int c : cols) {
      e.lo.push_back(root_lo_[c]);
      e.hi.push_back(root_hi_[c]);
    }
    e.cols = std::move(cols);
    cache_->entries.push_front(std::move(e));
    while (cache_->entries.size() > cache_->capacity) cache_->entries.pop_back();
  }

  bool SolveComponent(const std::vector<int>& cols, const std::vector<int>& rows) {
    const double tol = options_.bound_tolerance;
    LpModel model;
    const int m = static_cast<int>(cols.size());
    std::vector<int> local(n_, -1);
    for (int j = 0; j < m; ++j) {
      local[cols[j]] = j;
      model.col_lo.push_back(root_lo_[cols[j]]);
      model.col_hi.push_back(root_hi_[cols[j]]);
    }
    std::vector<int> sources;
    for (int r : rows) {
      const ReducedRow& row = reduced_[r];
      LpRow lp{.terms = {}, .lo = row.lo, .hi = row.hi};
      for (const LinearRow::Term& t : row.terms) lp.terms.push_back({local[t.var], t.coef});
      model.rows.push_back(std::move(lp));
      sources.push_back(row.source);
    }
    // Reuse the component's solver (and its basis) when the structure is unchanged.
    const auto lp_start = Clock::now();
    ComponentLp* lp = nullptr;
    for (ComponentLp& existing : solvers_) {
      if (existing.cols == cols && existing.row_sources == sources) {
        lp = &existing;
        break;
      }
    }
    auto same_pattern = [](const LpRow& a, const LpRow& b) {
      if (a.terms.size() != b.terms.size()) return false;
      for (std::size_t i = 0; i < a.terms.size(); ++i) {
        if (a.terms[i].col != b.terms[i].col) return false;
      }
      return true;
    };
    bool reload = lp == nullptr;
    if (lp != nullptr) {
      for (std::size_t r = 0; r < model.rows.size() && !reload; ++r) {
        reload = !same_pattern(model.rows[r], lp->rows[r]);
      }
    }
    if (lp == nullptr) {
      solvers_.push_back({.solver = factory_(), .cols = cols, .row_sources = sources, .rows = {}});
      CTAMP_DEMAND_MSG(solvers_.back().solver != nullptr, "make_lp_solver returned null");
      lp = &solvers_.back();
    }
    if (reload) {
      lp->solver->Load(model);
    } else {
      for (int j = 0; j < m; ++j) lp->solver->SetColumnBounds(j, model.col_lo[j], model.col_hi[j]);
      for (std::size_t r = 0; r < model.rows.size(); ++r) {
        const LpRow& a = model.rows[r];
        const LpRow& b = lp->rows[r];
        bool same = a.lo == b.lo && a.hi == b.hi;
        for (std::size_t i = 0; i < a.terms.size() && same; ++i)
          same = a.terms[i].coef == b.terms[i].coef;
        if (!same) lp->solver->SetRow(static_cast<int>(r), a);
      }
    }
    lp->rows = model.rows;
    summary_.lp_time_s += SecondsSince(lp_start);

    std::vector<double>& lo = model.col_lo;
    std::vector<double>& hi = model.col_hi;
    std::vector<char> cert_lo(m, 0), cert_hi(m, 0);
    const double cert_tol = tol + 1e-9;
    for (int j = 0; j < m; ++j) {
      if (hi[j] - lo[j] <= options_.fixed_width) {
        summary_.lp_skipped_fixed += 2;
        continue;
      }
      for (const bool maximize : {false, true}) {
        if (options_.skip_certified && (maximize ? cert_hi[j] : cert_lo[j])) {
          ++summary_.lp_skipped_certified;
          continue;
        }
        const auto start = Clock::now();
        const LpResult res = lp->solver->Optimize(j, maximize, options_.warm_start);
        summary_.lp_time_s += SecondsSince(start);
        ++summary_.lp_solves;
        summary_.lp_iterations += res.iterations;
        if (res.status == LpStatus::kInfeasible) {
          if (!options_.confirm_infeasible || ConfirmInfeasible(model)) {
            message_ = fmt::format("LP infeasible (component of {} with {} rows, e.g. {})",
                                   Name(cols[0]), rows.size(), Label(sources[0]));
            return false;
          }
          ++summary_.lp_failures;  // numerical trouble: keep the bounds of this component
          return WriteBack(cols, lo, hi);
        }
        if (res.status != LpStatus::kOptimal) {
          ++summary_.lp_failures;
          continue;
        }
        if (maximize) {
          hi[j] = std::min(hi[j], res.value + tol);
        } else {
          lo[j] = std::max(lo[j], res.value - tol);
        }
        if (lo[j] > hi[j]) std::swap(lo[j], hi[j]);
        const std::span<const double> x = lp->solver->Solution();
        for (int k = 0; k < m; ++k) {
          if (x[k] <= lo[k] + cert_tol) cert_lo[k] = 1;
          if (x[k] >= hi[k] - cert_tol) cert_hi[k] = 1;
        }
      }
    }
    return WriteBack(cols, lo, hi);
  }

  bool WriteBack(const std::vector<int>& cols, const std::vector<double>& lo,
                 const std::vector<double>& hi) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      root_lo_[cols[j]] = std::max(root_lo_[cols[j]], lo[j]);
      root_hi_[cols[j]] = std::min(root_hi_[cols[j]], hi[j]);
    }
    return true;
  }

  // Re-solves a model that an LP called infeasible, cold, with every bound relaxed.
  bool ConfirmInfeasible(const LpModel& model) {
    const double tol = options_.bound_tolerance;
    LpModel relaxed = model;
    for (int j = 0; j < relaxed.num_cols(); ++j) {
      relaxed.col_lo[j] -= tol * (1 + std::abs(relaxed.col_lo[j]));
      relaxed.col_hi[j] += tol * (1 + std::abs(relaxed.col_hi[j]));
    }
    for (LpRow& r : relaxed.rows) {
      r.lo -= tol * (1 + std::abs(r.lo));
      r.hi += tol * (1 + std::abs(r.hi));
    }
    const auto start = Clock::now();
    std::unique_ptr<LpSolver> solver = factory_();
    CTAMP_DEMAND_MSG(solver != nullptr, "make_lp_solver returned null");
    solver->Load(relaxed);
    const LpResult res = solver->Optimize(0, false, false);
    summary_.lp_time_s += SecondsSince(start);
    ++summary_.lp_solves;
    summary_.lp_iterations += res.iterations;
    return res.status == LpStatus::kInfeasible;
  }

  // Every variable's bounds from its root's: v = alpha root + beta.
  bool MapBack() {
    for (int i = 0; i < n_; ++i) {
      const Affine f = Find(i);
      const Interval v = Add(Scale({root_lo_[f.root], root_hi_[f.root]}, f.alpha), f.beta);
      if (!Tighten(i, v, &d_.lo[i], &d_.hi[i])) return false;
    }
    return true;
  }

  // Alg. 1 line 11: the average change of the interval widths.
  static double Dist(const Domain& a, const Domain& b, double tol) {
    if (a.lo.empty()) return 0;
    double sum = 0;
    for (std::size_t i = 0; i < a.lo.size(); ++i) {
      const double wa = a.hi[i] - a.lo[i], wb = b.hi[i] - b.lo[i];
      if (std::isinf(wa) || std::isinf(wb)) {
        if (std::isinf(wa) != std::isinf(wb)) return kInf;
        if (!SameInterval(a.lo[i], a.hi[i], b.lo[i], b.hi[i], tol)) return kInf;
        continue;
      }
      sum += std::abs(wa - wb);
    }
    return sum / static_cast<double>(a.lo.size());
  }

  const ConstraintNetwork& network_;
  const KinematicBounds& bounds_;
  const FilterOptions& options_;
  FilterSummary& summary_;
  Domain& d_;
  const int n_;
  FilterCache::Impl* cache_;
  LpSolverFactory factory_;
  std::string message_;

  std::vector<Row> rows_;
  int num_linear_rows_ = 0;
  std::vector<char> row_changed_;
  std::vector<Box3> kin_boxes_;
  std::vector<char> kin_valid_;

  // Presolve state of the current pass.
  std::vector<int> parent_;
  std::vector<double> alpha_;
  std::vector<Interval> beta_;
  std::vector<double> root_lo_, root_hi_;
  std::vector<char> is_const_;
  std::vector<ReducedRow> reduced_;

  std::vector<ComponentLp> solvers_;
};

void Accumulate(const FilterSummary& one, FilterSummary* total) {
  total->passes += one.passes;
  total->lp_solves += one.lp_solves;
  total->lp_skipped_certified += one.lp_skipped_certified;
  total->lp_skipped_fixed += one.lp_skipped_fixed;
  total->lp_failures += one.lp_failures;
  total->lp_iterations += one.lp_iterations;
  total->propagation_fixed += one.propagation_fixed;
  total->eliminated_fixed += one.eliminated_fixed;
  total->eliminated_equalities += one.eliminated_equalities;
  total->components_solved += one.components_solved;
  total->components_skipped += one.components_skipped;
  total->components_cached += one.components_cached;
  total->linearize_calls += one.linearize_calls;
  total->domains_created += one.domains_created;
  total->domains_kept += one.domains_kept;
  total->lp_time_s += one.lp_time_s;
  total->linearize_time_s += one.linearize_time_s;
  total->propagation_time_s += one.propagation_time_s;
}

}  // namespace

void FilterOptions::Validate() const {
  auto fail = [](const char* field, const std::string& what) {
    throw InputError("FilterOptions", 0, field, what);
  };
  auto check_nonneg = [&](const char* field, double v) {
    if (!(v >= 0) || !std::isfinite(v))
      fail(field, fmt::format("must be finite and >= 0, got {}", v));
  };
  check_nonneg("epsilon", epsilon);
  check_nonneg("bound_tolerance", bound_tolerance);
  check_nonneg("fixed_width", fixed_width);
  check_nonneg("equality_width", equality_width);
  if (max_passes < 1) fail("max_passes", fmt::format("must be >= 1, got {}", max_passes));
  if (propagation_sweeps < 1) {
    fail("propagation_sweeps", fmt::format("must be >= 1, got {}", propagation_sweeps));
  }
  if (propagation_rounds < 1) {
    fail("propagation_rounds", fmt::format("must be >= 1, got {}", propagation_rounds));
  }
  if (lp_max_iterations < 1) {
    fail("lp_max_iterations", fmt::format("must be >= 1, got {}", lp_max_iterations));
  }
}

std::string FilterSummary::BriefReport() const {
  return fmt::format(
      "{}: {}/{} domains kept, {} passes, {} LPs ({} skipped certified, {} not needed, {} "
      "failed), {} linearize calls, {} components solved ({} skipped, {} cached), {} fixed + {} "
      "substituted variables eliminated; {:.3f} ms (LP {:.3f} ms, linearize {:.3f} ms, "
      "propagation {:.3f} ms){}",
      consistent() ? "consistent" : "inconsistent", domains_kept, domains_created, passes,
      lp_solves, lp_skipped_certified, lp_skipped_fixed, lp_failures, linearize_calls,
      components_solved, components_skipped, components_cached, eliminated_fixed,
      eliminated_equalities, time_s * 1e3, lp_time_s * 1e3, linearize_time_s * 1e3,
      propagation_time_s * 1e3, message.empty() || consistent() ? "" : " — " + message);
}

FilterSummary FilterDomain(const ConstraintNetwork& network, const KinematicBounds& bounds,
                           const FilterOptions& options, Domain* domain, FilterCache* cache) {
  options.Validate();
  CTAMP_DEMAND(domain != nullptr);
  const auto start = Clock::now();
  FilterSummary summary;
  summary.domains_created = 1;
  auto inconsistent = [&](std::string why) {
    domain->MakeEmpty();
    summary.status = FilterSummary::Status::kInconsistent;
    summary.message = std::move(why);
    summary.time_s = SecondsSince(start);
    return summary;
  };
  const std::size_t n = network.variables.size();
  if (n == 0) {
    // Nothing to filter; a network without variables has no rows either. (Its only domain
    // is the empty vector, which Domain::IsEmpty cannot tell from the empty domain.)
    CTAMP_DEMAND(network.rows.empty() && network.kinematic.empty());
    summary.domains_kept = 1;
    summary.message = "consistent";
    summary.time_s = SecondsSince(start);
    return summary;
  }
  if (domain->IsEmpty()) return inconsistent("the domain was empty on entry");
  CTAMP_DEMAND_MSG(domain->lo.size() == n && domain->hi.size() == n,
                   "domain size does not match the network");
  for (std::size_t i = 0; i < n; ++i) {
    double& lo = domain->lo[i];
    double& hi = domain->hi[i];
    if (std::isnan(lo) || std::isnan(hi)) {
      throw InputError("domain", 0, network.variables[i].name, "bound is NaN");
    }
    if (lo > hi) {
      if (lo - hi > options.bound_tolerance) {
        return inconsistent(fmt::format("the bounds of {} cross: [{:.9g}, {:.9g}]",
                                        network.variables[i].name, lo, hi));
      }
      std::swap(lo, hi);
    }
  }
  FilterCache::Impl* memory = nullptr;
  if (cache != nullptr) {
    memory = &cache->impl();
    if (memory->num_vars != n) {
      memory->entries.clear();
      memory->num_vars = n;
    }
  }
  Filter filter(network, bounds, options, &summary, domain, memory);
  if (!filter.Run()) return inconsistent(filter.message());
  summary.domains_kept = 1;
  summary.message = "consistent";
  summary.time_s = SecondsSince(start);
  return summary;
}

FilterSummary FilterDomainList(const ConstraintNetwork& network, const KinematicBounds& bounds,
                               const FilterOptions& options, DomainList* domains,
                               FilterCache* cache) {
  options.Validate();
  CTAMP_DEMAND(domains != nullptr);
  const auto start = Clock::now();
  FilterSummary total;
  DomainList kept;
  std::string last_message = "the domain list was empty";
  for (Domain& d : *domains) {
    const FilterSummary one = FilterDomain(network, bounds, options, &d, cache);
    Accumulate(one, &total);
    if (one.consistent()) {
      kept.push_back(std::move(d));
    } else {
      last_message = one.message;
    }
  }
  *domains = std::move(kept);
  total.status =
      domains->empty() ? FilterSummary::Status::kInconsistent : FilterSummary::Status::kConsistent;
  total.message =
      domains->empty() ? "every domain is inconsistent; last: " + last_message : "consistent";
  total.time_s = SecondsSince(start);
  return total;
}

int FirstInconsistentPrefix(int num_actions,
                            const std::function<ConstraintNetwork(int)>& build_prefix,
                            const KinematicBounds& bounds, const FilterOptions& options) {
  if (num_actions < 0) {
    throw InputError("FirstInconsistentPrefix", 0, "num_actions",
                     fmt::format("must be >= 0, got {}", num_actions));
  }
  auto inconsistent = [&](int k) {
    const ConstraintNetwork net = build_prefix(k);
    DomainList list = InitialDomains(net);
    return !FilterDomainList(net, bounds, options, &list).consistent();
  };
  if (num_actions == 0 || !inconsistent(num_actions)) return 0;
  // Binary search is valid because inconsistency is monotone in k: the network of the
  // first k actions has a subset of the variables and rows of the network of the first
  // k + 1 actions (later actions only add variables and rows, and the initial bounds of the
  // shared variables are the same), so every point of the longer prefix's feasible set
  // projects onto a point of the shorter one's; an empty feasible set for k stays empty for
  // every longer prefix. (The filter proves emptiness of a relaxation, so it inherits this
  // up to the kinematic re-linearisation, which depends on the box it is computed on.)
  int lo = 1, hi = num_actions;  // invariant: prefix hi is inconsistent
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (inconsistent(mid)) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  return hi;
}

}  // namespace ctamp
