#pragma once

// FilterDomain (Alg. 1) and FilterDomainList (Alg. 3) of §VI-A and §VI-D: narrow the
// intervals of every variable of a ConstraintNetwork to the bounds the linear constraints
// (with the kinematic rows C_K re-linearised on the current box) imply, by interval
// propagation, presolve and optimisation-based bound tightening with warm-started LPs.
// The filter is conservative: it removes only what is provably infeasible. See
// docs/filtering.md for the algorithm, each speed-up and measured figures.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "ctamp/constraints/network.h"
#include "ctamp/filter/lp_solver.h"
#include "ctamp/kinmap/kinematic_bounds.h"

namespace ctamp {

/// Settings of FilterDomain. Every speed-up can be switched off so its effect can be
/// measured; with all of them off the filter is the plain Alg. 1 (2N LPs per pass, repeated
/// until Dist <= epsilon).
struct FilterOptions {
  /// Alg. 1 line 11: stop when the average shrink of the interval widths in one pass is at
  /// most this (metres or radians). Must be >= 0.
  double epsilon = 1e-3;
  /// Upper limit on the passes of Alg. 1 (each: UpdateKinematicConstraints + one sweep). >= 1.
  int max_passes = 20;
  /// Every derived bound (LP optimum, propagation, presolve) is moved outward by this before
  /// it is intersected with the current bound, and a lower bound above an upper bound by at
  /// most this is not an inconsistency. Guards against LP and rounding tolerances. >= 0.
  double bound_tolerance = 1e-7;
  /// A variable whose interval is at most this wide counts as fixed (it is eliminated and
  /// no LP is solved for it). Eliminating a nearly fixed variable replaces it by its
  /// interval, a relaxation, so this is conservative too. >= 0.
  double fixed_width = 1e-6;

  /// (1) Interval (bound) propagation over the linear rows before any LP.
  bool propagate = true;
  /// Maximum sweeps over all rows per propagation round. >= 1.
  int propagation_sweeps = 5;
  /// Maximum rounds of {propagate, re-linearise the C_K rows whose box shrank} per pass. >= 1.
  int propagation_rounds = 3;
  /// (2) Fixed-variable elimination: variables with width <= fixed_width become constants.
  bool eliminate_fixed = true;
  /// (3) Presolve: singleton rows become bounds, two-variable equalities v_b = a v_a + c
  /// (grasp, transfer, stack) substitute v_b away.
  bool substitute_equalities = true;
  /// A row whose two remaining variables have a range (hi - lo) at most this wide is
  /// substituted as an equality (its range carried as an interval offset). >= 0.
  double equality_width = 1e-6;
  /// (4) Split the LP into independent components (connected by shared non-fixed
  /// variables) and re-solve only components whose rows or bounds changed (the changed
  /// components are solved together, as one block-diagonal LP).
  bool split_components = true;
  /// (5) Warm start each LP from the basis of the previous one (one solver per component,
  /// kept across the passes of one call).
  bool warm_start = true;
  /// (6) Skip the min (max) LP of a variable when an earlier LP solution of the same
  /// component already had it at its current lower (upper) bound.
  bool skip_certified = true;
  /// (7) Stop after a pass when UpdateKinematicConstraints changes no C_K row (for a fixed
  /// polytope one sweep already gives exact bounds); otherwise repeat until Dist <= epsilon.
  bool stop_when_kinematics_unchanged = true;
  /// When an LP reports infeasibility, re-solve it cold with every bound relaxed by
  /// bound_tolerance and declare the domain empty only if that is infeasible too.
  bool confirm_infeasible = true;
  /// Simplex iteration limit per LP (for the default CLP backend). >= 1.
  int lp_max_iterations = 10000;
  /// Makes the LP backend; empty means CLP (MakeClpLpSolver).
  LpSolverFactory make_lp_solver;

  /// @throws InputError ("FilterOptions", 0, field, what) for an impossible value.
  void Validate() const;
};

/// Optional memory of FilterDomain between calls on one network (during search): the LP
/// components each call left at their bound-tightening fixpoint (their rows and resulting
/// bounds). A later call skips a component whose rows and bounds match an entry (within the
/// tolerances): solving it again could not tighten anything. Skipping keeps bounds, so a
/// cache never makes the filter less conservative. Not thread-safe; one per search thread.
class FilterCache {
 public:
  /// @param capacity  components remembered (the oldest are forgotten first); >= 1.
  explicit FilterCache(std::size_t capacity = 512);
  ~FilterCache();
  FilterCache(const FilterCache&) = delete;
  FilterCache& operator=(const FilterCache&) = delete;
  /// Forgets every entry.
  void Clear();
  /// Number of remembered components.
  std::size_t size() const;

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// What one call of FilterDomain or FilterDomainList did (counts summed over domains).
struct FilterSummary {
  enum class Status {
    kConsistent,    ///< at least one domain is non-empty after filtering
    kInconsistent,  ///< every domain was proved empty
  };
  Status status = Status::kConsistent;
  std::string message;            ///< why a domain is empty, or "consistent"
  int passes = 0;                 ///< passes of Alg. 1's loop
  int lp_solves = 0;              ///< LPs solved
  int lp_skipped_certified = 0;   ///< min/max LPs skipped by trick (6)
  int lp_skipped_fixed = 0;       ///< min/max LPs not needed: variable fixed or unconstrained
  int lp_failures = 0;            ///< LPs that stopped without proof (bounds kept)
  long lp_iterations = 0;         ///< simplex iterations of all LPs
  int propagation_fixed = 0;      ///< variables that propagation alone fixed
  int eliminated_fixed = 0;       ///< fixed variables eliminated before the LPs (all passes)
  int eliminated_equalities = 0;  ///< variables substituted away by equalities (all passes)
  int components_solved = 0;      ///< LP components solved (all passes)
  int components_skipped = 0;     ///< components skipped because nothing changed in them
  int components_cached = 0;      ///< components skipped because a FilterCache had them
  int linearize_calls = 0;        ///< calls of KinematicBounds::Linearize
  int domains_created = 0;        ///< domains given to the filter
  int domains_kept = 0;           ///< domains non-empty after filtering
  double time_s = 0;              ///< wall time of the call
  double lp_time_s = 0;           ///< of which in the LP backend
  double linearize_time_s = 0;    ///< of which in Linearize
  double propagation_time_s = 0;  ///< of which in propagation and presolve

  bool consistent() const { return status == Status::kConsistent; }
  /// One line for the CLI, e.g. "consistent: 3/9 domains, 2 passes, 40 LPs (51 skipped)...".
  std::string BriefReport() const;
};

/// Alg. 1 (§VI-A): narrows `*domain` with the network's linear rows and its kinematic
/// constraints, re-linearised by `bounds` on the current box of each TCP. On inconsistency
/// `*domain` is made empty (Domain::MakeEmpty) and the summary says why.
/// @param domain  one bound pair per network variable; an empty domain stays empty (a
///                network without variables is consistent). If Linearize throws, `*domain`
///                is left partly narrowed (still conservative).
/// @param cache   optional, see FilterCache; it must only ever see this network (it is
///                cleared when the network's size changes).
/// @throws InputError for invalid options or a NaN bound in `*domain`; whatever
///         `bounds.Linearize` throws (unknown map pair).
[[nodiscard]] FilterSummary FilterDomain(const ConstraintNetwork& network,
                                         const KinematicBounds& bounds,
                                         const FilterOptions& options, Domain* domain,
                                         FilterCache* cache = nullptr);

/// Alg. 3 (§VI-D): filters each domain of `*domains` and removes the empty ones.
/// Status kInconsistent when none is left.
[[nodiscard]] FilterSummary FilterDomainList(const ConstraintNetwork& network,
                                             const KinematicBounds& bounds,
                                             const FilterOptions& options, DomainList* domains,
                                             FilterCache* cache = nullptr);

/// The "culprit action" of an inconsistent sequence: the smallest k in [1, num_actions]
/// such that the network of the first k actions, `build_prefix(k)`, filters to an empty
/// domain list (InitialDomains then FilterDomainList), or 0 when the full network is
/// consistent. Uses binary search (about log2(num_actions) + 1 filterings).
/// @throws InputError when num_actions < 0; whatever build_prefix or the filter throws.
[[nodiscard]] int FirstInconsistentPrefix(int num_actions,
                                          const std::function<ConstraintNetwork(int)>& build_prefix,
                                          const KinematicBounds& bounds,
                                          const FilterOptions& options);

}  // namespace ctamp
