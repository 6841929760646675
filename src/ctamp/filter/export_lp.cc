#include "ctamp/filter/export_lp.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "ctamp/common/error.h"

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

void WriteRow(const std::string& name, const std::string& expr, double lo, double hi,
              std::ostream& out) {
  if (lo == hi) {
    out << " " << name << ": " << expr << " = " << Number(lo) << "\n";
  } else if (std::isfinite(lo) && std::isfinite(hi)) {
    out << " " << name << "_lo: " << expr << " >= " << Number(lo) << "\n";
    out << " " << name << "_hi: " << expr << " <= " << Number(hi) << "\n";
  } else if (std::isfinite(lo)) {
    out << " " << name << ": " << expr << " >= " << Number(lo) << "\n";
  } else if (std::isfinite(hi)) {
    out << " " << name << ": " << expr << " <= " << Number(hi) << "\n";
  } else {
    out << "\\ " << name << " is unbounded on both sides and left out\n";
  }
}

}  // namespace

void ExportLp(const ConstraintNetwork& network, const Domain& domain, const KinematicBounds& bounds,
              std::ostream& out) {
  const std::size_t n = network.variables.size();
  if (domain.IsEmpty()) throw InputError("domain", 0, "domain", "the domain is empty: no LP");
  if (domain.lo.size() != n || domain.hi.size() != n) {
    throw InputError("domain", 0, "domain",
                     fmt::format("has {} bounds, the network {} variables", domain.lo.size(), n));
  }
  if (n == 0) throw InputError("domain", 0, "domain", "the network has no variables");
  std::vector<std::string> names(n);
  std::set<std::string> used;
  for (std::size_t i = 0; i < n; ++i) {
    std::string s = Sanitize(network.variables[i].name);
    if (used.contains(Lower(s))) s += fmt::format("_{}", i);
    used.insert(Lower(s));
    names[i] = s;
  }
  out << "\\ ctamp: the LP of one domain of a constraint network\n";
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
  for (std::size_t r = 0; r < network.rows.size(); ++r) {
    const LinearRow& row = network.rows[r];
    for (const LinearRow::Term& t : row.terms) {
      CTAMP_DEMAND(t.var >= 0 && t.var < static_cast<int>(n));
    }
    if (!row.label.empty()) out << "\\ " << row.label << "\n";
    WriteRow(fmt::format("r{}", r), Expression(row.terms, names), row.lo, row.hi, out);
  }
  for (std::size_t k = 0; k < network.kinematic.size(); ++k) {
    const KinematicConstraint& kc = network.kinematic[k];
    Box3 box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = domain.lo[kc.vars[a]];
      box.hi[a] = domain.hi[kc.vars[a]];
    }
    const LinearBounds lb = bounds.Linearize(kc.arm, kc.pair, box);
    const std::string& gamma = names[kc.vars[3]];
    out << fmt::format("\\ C_K({}) {} {}\n", kc.action, kc.arm == Arm::kLeft ? "left" : "right",
                       kc.pair);
    if (!lb.feasible) {
      out << "\\ no reachable cell in the TCP box: two contradictory rows, as the filter finds\n";
      out << " ck" << k << "_unreachable_lo: " << gamma << " >= 1\n";
      out << " ck" << k << "_unreachable_hi: " << gamma << " <= 0\n";
      continue;
    }
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d& nv = side == 0 ? lb.n_lo : lb.n_hi;
      const std::vector<LinearRow::Term> terms = {
          {kc.vars[3], 1.0}, {kc.vars[0], -nv.x()}, {kc.vars[1], -nv.y()}, {kc.vars[2], -nv.z()}};
      const double inf = std::numeric_limits<double>::infinity();
      WriteRow(fmt::format("ck{}_{}", k, side == 0 ? "min" : "max"), Expression(terms, names),
               side == 0 ? lb.m_lo : -inf, side == 0 ? inf : lb.m_hi, out);
    }
  }
  out << "Bounds\n";
  for (std::size_t i = 0; i < n; ++i) {
    const double lo = domain.lo[i], hi = domain.hi[i];
    if (std::isnan(lo) || std::isnan(hi)) {
      throw InputError("domain", 0, network.variables[i].name, "bound is NaN");
    }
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

}  // namespace ctamp
