#include "ctamp/constraints/dual_graph.h"

#include <algorithm>
#include <map>
#include <set>

#include "ctamp/constraints/build_network.h"

namespace ctamp {
namespace {

std::string DotQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

DualGraph BuildDualGraph(const ConstraintNetwork& network) {
  std::vector<bool> fixed(network.variables.size());
  for (size_t i = 0; i < network.variables.size(); ++i) {
    fixed[i] = network.variables[i].lo == network.variables[i].hi;
  }
  for (int k : network.periodic) fixed[k] = true;

  DualGraph graph;
  std::map<std::string, int> index;
  for (const std::string& name : ConstraintInstances(network)) {
    index[name] = static_cast<int>(graph.nodes.size());
    graph.nodes.push_back({.name = name, .vars = {}});
  }
  std::vector<std::set<int>> vars(graph.nodes.size());
  for (const LinearRow& row : network.rows) {
    std::set<int>& s = vars[index.at(std::string(ConstraintInstanceName(row)))];
    for (const LinearRow::Term& t : row.terms) {
      if (!fixed[t.var]) s.insert(t.var);
    }
  }
  for (const KinematicConstraint& k : network.kinematic) {
    std::set<int>& s = vars[index.at(ConstraintInstanceName(k))];
    for (int v : k.vars) {
      if (!fixed[v]) s.insert(v);
    }
  }
  for (size_t n = 0; n < graph.nodes.size(); ++n) {
    graph.nodes[n].vars.assign(vars[n].begin(), vars[n].end());
  }
  for (size_t a = 0; a < graph.nodes.size(); ++a) {
    for (size_t b = a + 1; b < graph.nodes.size(); ++b) {
      std::vector<int> shared;
      std::set_intersection(vars[a].begin(), vars[a].end(), vars[b].begin(), vars[b].end(),
                            std::back_inserter(shared));
      if (!shared.empty()) {
        graph.edges.push_back(
            {.a = static_cast<int>(a), .b = static_cast<int>(b), .vars = std::move(shared)});
      }
    }
  }
  return graph;
}

std::string CompactVariableList(const ConstraintNetwork& network, const std::vector<int>& vars) {
  // Group "who.coord@state" names by (who, state), keeping the order of first appearance.
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;
  std::vector<std::string> others;
  for (int v : vars) {
    const std::string& name = network.variables[v].name;
    const auto dot = name.find('.');
    const auto at = name.rfind('@');
    if (dot == std::string::npos || at == std::string::npos || at < dot) {
      others.push_back(name);
      continue;
    }
    const std::string key = name.substr(0, dot) + "\x01" + name.substr(at);
    const std::string coord = name.substr(dot + 1, at - dot - 1);
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&key](const auto& g) { return g.first == key; });
    if (it == groups.end()) {
      groups.push_back({key, {coord}});
    } else {
      it->second.push_back(coord);
    }
  }
  std::string out;
  for (const auto& [key, coords] : groups) {
    const auto sep = key.find('\x01');
    std::string c = coords.size() == 1 ? coords[0] : "{";
    if (coords.size() > 1) {
      for (size_t i = 0; i < coords.size(); ++i) c += (i ? "," : "") + coords[i];
      c += "}";
    }
    out += (out.empty() ? "" : ", ") + key.substr(0, sep) + "." + c + key.substr(sep + 1);
  }
  for (const std::string& o : others) out += (out.empty() ? "" : ", ") + o;
  return out;
}

void WriteDualGraphDot(const ConstraintNetwork& network, std::ostream& out) {
  const DualGraph graph = BuildDualGraph(network);
  out << "graph dual_constraint_graph {\n"
      << "  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n"
      << "  edge [fontname=\"Helvetica\", fontsize=10];\n";
  for (const DualGraph::Node& n : graph.nodes) {
    std::string label = n.name;
    if (!n.vars.empty()) {
      label += '\n';
      label += CompactVariableList(network, n.vars);
    }
    out << "  " << DotQuote(n.name) << " [label=" << DotQuote(label) << "];\n";
  }
  for (const DualGraph::Edge& e : graph.edges) {
    out << "  " << DotQuote(graph.nodes[e.a].name) << " -- " << DotQuote(graph.nodes[e.b].name)
        << " [label=" << DotQuote(CompactVariableList(network, e.vars)) << "];\n";
  }
  out << "}\n";
}

}  // namespace ctamp
