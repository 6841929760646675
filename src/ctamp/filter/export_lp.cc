#include "ctamp/filter/export_lp.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "ctamp/common/error.h"
#include "ctamp/filter/lp_solver.h"

namespace ctamp {
namespace {

constexpr std::size_t kMaxNameLength = 200;  // CPLEX LP allows 255

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool IsKeyword(const std::string& name) {
  static const std::set<std::string> kKeywords = {
      "free",     "inf",     "infinity", "st",       "s.t.",     "subject",  "such",     "to",
      "end",      "bounds",  "bound",    "minimize", "maximize", "minimise", "maximise", "min",
      "max",      "general", "generals", "gen",      "binary",   "binaries", "bin",      "integer",
      "integers", "semi",    "semis",    "sec",      "sos",      "obj",      "nan"};
  return kKeywords.contains(Lower(name));
}

std::string Sanitize(const std::string& raw) {
  std::string s;
  for (char c : raw) {
    s += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
  }
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0])) || IsKeyword(s))
    s.insert(0, "v_");
  // A name like "e12" could be read as part of a number by some readers.
  if ((s[0] == 'e' || s[0] == 'E') && s.size() > 1 &&
      std::all_of(s.begin() + 1, s.end(), [](char c) { return std::isdigit(c) != 0; })) {
    s.insert(0, "v_");
  }
  if (s.size() > kMaxNameLength) s.resize(kMaxNameLength);
  return s;
}

// Shortest representation that reads back to the same double.
std::string Number(double v) { return fmt::format("{}", v); }

// " + 2 x - 1 y" with the first sign written as "-" or nothing.
std::string Expression(const std::vector<LinearRow::Term>& terms,
                       const std::vector<std::string>& names) {
  std::string out;
  for (const LinearRow::Term& t : terms) {
    if (t.coef == 0) continue;
    if (out.empty()) {
      out += t.coef < 0 ? "- " : "";
    } else {
      out += t.coef < 0 ? " - " : " + ";
    }
    out += Number(std::abs(t.coef)) + " " + names[t.var];
  }
  if (out.empty() && !terms.empty()) out = fmt::format("0 {}", names[terms[0].var]);
  return out;
}

// One row of the exported LP before it is written: lo <= terms <= hi, a part of constraint
// `group` (a linear row of the network, or one kinematic constraint's C_K rows).
struct ExportRow {
  std::string name;
  std::vector<LinearRow::Term> terms;
  double lo = 0;
  double hi = 0;
  int group = 0;
};

// The LP of `domain`: its constraints (LpConstraint, one per group) and rows. The C_K rows
// are linearised by `bounds` on the domain's TCP boxes.
struct ExportModel {
  std::vector<LpConstraint> constraints;
  std::vector<std::string> comments;  // per group, written before its rows
  std::vector<ExportRow> rows;
};

ExportModel BuildModel(const ConstraintNetwork& network, const Domain& domain,
                       const KinematicBounds& bounds) {
  const double inf = std::numeric_limits<double>::infinity();
  ExportModel m;
  for (std::size_t r = 0; r < network.rows.size(); ++r) {
    const LinearRow& row = network.rows[r];
    for (const LinearRow::Term& t : row.terms) {
      CTAMP_DEMAND(t.var >= 0 && t.var < static_cast<int>(network.variables.size()));
    }
    const int group = static_cast<int>(m.constraints.size());
    const std::string name = fmt::format("r{}", r);
    const bool ranged = row.lo != row.hi && std::isfinite(row.lo) && std::isfinite(row.hi);
    m.constraints.push_back({.label = row.label.empty() ? name : row.label,
                             .rows = ranged ? name + "_lo, " + name + "_hi" : name});
    m.comments.push_back(row.label.empty() ? "" : "\\ " + row.label + "\n");
    m.rows.push_back(
        {.name = name, .terms = row.terms, .lo = row.lo, .hi = row.hi, .group = group});
  }
  for (std::size_t k = 0; k < network.kinematic.size(); ++k) {
    const KinematicConstraint& kc = network.kinematic[k];
    Box3 box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = domain.lo[kc.vars[a]];
      box.hi[a] = domain.hi[kc.vars[a]];
    }
    const LinearBounds lb = bounds.Linearize(kc.arm, kc.pair, box);
    const int group = static_cast<int>(m.constraints.size());
    const std::string label =
        fmt::format("C_K({}) {} {}", kc.action, kc.arm == Arm::kLeft ? "left" : "right", kc.pair);
    std::string comment = "\\ " + label + "\n";
    const std::vector<LinearRow::Term> gamma = {{kc.vars[3], 1.0}};
    if (!lb.feasible) {
      comment +=
          "\\ no reachable cell in the TCP box: two contradictory rows, as the filter finds\n";
      m.constraints.push_back(
          {.label = label + " (no reachable cell in the TCP box)",
           .rows = fmt::format("ck{0}_unreachable_lo, ck{0}_unreachable_hi", k)});
      m.rows.push_back({fmt::format("ck{}_unreachable_lo", k), gamma, 1, inf, group});
      m.rows.push_back({fmt::format("ck{}_unreachable_hi", k), gamma, -inf, 0, group});
    } else {
      m.constraints.push_back({.label = label, .rows = fmt::format("ck{0}_min, ck{0}_max", k)});
      for (int side = 0; side < 2; ++side) {
        const Eigen::Vector3d& nv = side == 0 ? lb.n_lo : lb.n_hi;
        m.rows.push_back({.name = fmt::format("ck{}_{}", k, side == 0 ? "min" : "max"),
                          .terms = {{kc.vars[3], 1.0},
                                    {kc.vars[0], -nv.x()},
                                    {kc.vars[1], -nv.y()},
                                    {kc.vars[2], -nv.z()}},
                          .lo = side == 0 ? lb.m_lo : -inf,
                          .hi = side == 0 ? inf : lb.m_hi,
                          .group = group});
      }
    }
    m.comments.push_back(comment);
  }
  return m;
}

void WriteRow(const ExportRow& row, const std::vector<std::string>& names, std::ostream& out) {
  const std::string expr = Expression(row.terms, names);
  const double lo = row.lo, hi = row.hi;
  if (lo == hi) {
    out << " " << row.name << ": " << expr << " = " << Number(lo) << "\n";
  } else if (std::isfinite(lo) && std::isfinite(hi)) {
    out << " " << row.name << "_lo: " << expr << " >= " << Number(lo) << "\n";
    out << " " << row.name << "_hi: " << expr << " <= " << Number(hi) << "\n";
  } else if (std::isfinite(lo)) {
    out << " " << row.name << ": " << expr << " >= " << Number(lo) << "\n";
  } else if (std::isfinite(hi)) {
    out << " " << row.name << ": " << expr << " <= " << Number(hi) << "\n";
  } else {
    out << "\\ " << row.name << " is unbounded on both sides and left out\n";
  }
}

void CheckDomain(const ConstraintNetwork& network, const Domain& domain) {
  const std::size_t n = network.variables.size();
  if (domain.IsEmpty()) throw InputError("domain", 0, "domain", "the domain is empty: no LP");
  if (domain.lo.size() != n || domain.hi.size() != n) {
    throw InputError("domain", 0, "domain",
                     fmt::format("has {} bounds, the network {} variables", domain.lo.size(), n));
  }
  if (n == 0) throw InputError("domain", 0, "domain", "the network has no variables");
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(domain.lo[i]) || std::isnan(domain.hi[i])) {
      throw InputError("domain", 0, network.variables[i].name, "bound is NaN");
    }
  }
}

// Bounds of the LP that FindInfeasibleLp calls infeasible are relaxed by this many bound
// tolerances: the filter ignores crossings below one, and other solvers' feasibility
// tolerances (1e-7 to 1e-6) must not turn the verdict.
constexpr double kCertificateRelaxation = 10;

LpModel ToLpModel(const ExportModel& model, const std::vector<bool>& active, const Domain& domain,
                  double slack) {
  LpModel lp;
  for (std::size_t i = 0; i < domain.lo.size(); ++i) {
    lp.col_lo.push_back(domain.lo[i] - slack);
    lp.col_hi.push_back(domain.hi[i] + slack);
  }
  for (const ExportRow& row : model.rows) {
    if (!active[row.group]) continue;
    LpRow r;
    r.lo = row.lo;
    r.hi = row.hi;
    for (const LinearRow::Term& t : row.terms) r.terms.push_back({t.var, t.coef});
    lp.rows.push_back(std::move(r));
  }
  return lp;
}

// Is the LP of `model`'s rows in `active` groups, with the domain's bounds widened by `slack`,
// proved infeasible?
bool ProvedInfeasible(const ExportModel& model, const std::vector<bool>& active,
                      const Domain& domain, double slack, int max_iterations) {
  for (std::size_t i = 0; i < domain.lo.size(); ++i) {
    if (domain.lo[i] - slack > domain.hi[i] + slack) return true;
  }
  const std::unique_ptr<LpSolver> solver = MakeClpLpSolver({.max_iterations = max_iterations});
  solver->Load(ToLpModel(model, active, domain, slack));
  return solver->Optimize(0, /*maximize=*/false, /*warm_start=*/false).status ==
         LpStatus::kInfeasible;
}

// One pass of Alg. 1 with LPs only: every bound of `*domain` becomes the variable's minimum
// and maximum over the (feasible) LP of `model`, moved outward by `tolerance` as the filter
// does. Returns the largest change of a bound.
double TightenByLp(const ExportModel& model, double tolerance, int max_iterations, Domain* domain) {
  const std::vector<bool> all(model.constraints.size(), true);
  const std::unique_ptr<LpSolver> solver = MakeClpLpSolver({.max_iterations = max_iterations});
  solver->Load(ToLpModel(model, all, *domain, 0));
  double change = 0;
  for (std::size_t i = 0; i < domain->lo.size(); ++i) {
    if (domain->lo[i] == domain->hi[i]) continue;
    for (const bool maximize : {false, true}) {
      const LpResult r = solver->Optimize(static_cast<int>(i), maximize, /*warm_start=*/true);
      if (r.status != LpStatus::kOptimal) continue;  // proves nothing: keep the bound
      double& bound = maximize ? domain->hi[i] : domain->lo[i];
      const double derived = maximize ? r.value + tolerance : r.value - tolerance;
      if (maximize ? derived < bound : derived > bound) {
        change = std::max(change, std::abs(derived - bound));
        bound = derived;
      }
    }
    solver->SetColumnBounds(static_cast<int>(i), domain->lo[i], domain->hi[i]);
  }
  return change;
}

}  // namespace

void ExportLp(const ConstraintNetwork& network, const Domain& domain, const KinematicBounds& bounds,
              std::ostream& out, const std::vector<std::string>& notes) {
  CheckDomain(network, domain);
  const std::size_t n = network.variables.size();
  std::vector<std::string> names(n);
  std::set<std::string> used;
  for (std::size_t i = 0; i < n; ++i) {
    std::string s = Sanitize(network.variables[i].name);
    if (used.contains(Lower(s))) s += fmt::format("_{}", i);
    used.insert(Lower(s));
    names[i] = s;
  }
  const ExportModel model = BuildModel(network, domain, bounds);
  out << "\\ ctamp: the LP of one domain of a constraint network\n";
  for (const std::string& note : notes) out << "\\ " << note << "\n";
  out << fmt::format("\\ {} variables, {} linear rows, {} kinematic constraints (2 rows each)\n", n,
                     network.rows.size(), network.kinematic.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (names[i] != network.variables[i].name) {
      out << "\\ " << names[i] << " = " << network.variables[i].name << "\n";
    }
  }
  // The dummy objective names every variable (coefficient 0), so that readers that number
  // columns by first appearance keep the network's order.
  out << "Minimize\n obj:";
  for (std::size_t i = 0; i < n; ++i) {
    out << (i == 0 ? " 0 " : " + 0 ") << names[i];
    if (i % 8 == 7 && i + 1 < n) out << "\n ";
  }
  out << "\nSubject To\n";
  int group = -1;
  for (const ExportRow& row : model.rows) {
    if (row.group != group) {
      group = row.group;
      out << model.comments[group];
    }
    WriteRow(row, names, out);
  }
  out << "Bounds\n";
  for (std::size_t i = 0; i < n; ++i) {
    const double lo = domain.lo[i], hi = domain.hi[i];
    if (lo == hi) {
      out << " " << names[i] << " = " << Number(lo) << "\n";
    } else if (std::isinf(lo) && std::isinf(hi)) {
      out << " " << names[i] << " free\n";
    } else {
      out << " " << (std::isinf(lo) ? "-inf" : Number(lo)) << " <= " << names[i]
          << " <= " << (std::isinf(hi) ? "+inf" : Number(hi)) << "\n";
    }
  }
  out << "End\n";
}

InfeasibleLp FindInfeasibleLp(const ConstraintNetwork& network, const Domain& domain,
                              const KinematicBounds& bounds, const FilterOptions& options) {
  options.Validate();
  CheckDomain(network, domain);
  const double slack = kCertificateRelaxation * options.bound_tolerance;
  // Alg. 1 with LPs only: each pass solves the LP of the current box (C_K linearised on it)
  // for every bound, so the pass that would empty the domain starts from a box whose LP is
  // infeasible. No propagation: it may re-linearise inside a pass, on a box whose LP we
  // would then never write.
  InfeasibleLp result;
  Domain current = domain;
  const int max_passes = 10 * options.max_passes;
  for (int pass = 0; pass <= max_passes; ++pass) {
    const ExportModel model = BuildModel(network, current, bounds);
    std::vector<bool> active(model.constraints.size(), true);
    if (ProvedInfeasible(model, active, current, slack, options.lp_max_iterations)) {
      result.found = true;
      result.passes = pass;
      // Deletion filter: drop every constraint without which the LP stays infeasible; what
      // is left is irreducible.
      for (std::size_t g = 0; g < active.size(); ++g) {
        active[g] = false;
        if (!ProvedInfeasible(model, active, current, slack, options.lp_max_iterations)) {
          active[g] = true;
        }
      }
      for (std::size_t g = 0; g < active.size(); ++g) {
        if (active[g]) result.constraints.push_back(model.constraints[g]);
      }
      result.domain = std::move(current);
      return result;
    }
    if (pass == max_passes) break;
    // A fixpoint: no LP on the way will be infeasible.
    const double change =
        TightenByLp(model, options.bound_tolerance, options.lp_max_iterations, &current);
    if (change <= options.bound_tolerance) break;
  }
  return result;
}

}  // namespace ctamp
