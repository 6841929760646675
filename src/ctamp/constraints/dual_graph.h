#pragma once

// The dual constraint graph of §VII-C (Figs. 10-14): one node per constraint instance, an edge
// between two instances that share a variable which is not fixed, labelled by those variables.

#include <ostream>
#include <string>
#include <vector>

#include "ctamp/constraints/network.h"

namespace ctamp {

struct DualGraph {
  struct Node {
    std::string name;       ///< "C_G(1)", "C_K(2)", "C_S(4)", "C_F(cup1)", ...
    std::vector<int> vars;  ///< its non-fixed variables, ascending
  };
  struct Edge {
    int a = 0, b = 0;       ///< node indices, a < b
    std::vector<int> vars;  ///< the shared non-fixed variables, ascending
  };
  std::vector<Node> nodes;  ///< in ConstraintInstances order
  std::vector<Edge> edges;  ///< sorted by (a, b)
};

/// The dual graph of the network. A variable counts as fixed when its initial bounds are equal
/// (initial object poses) or it is periodic (k is fixed in every domain of the list).
DualGraph BuildDualGraph(const ConstraintNetwork& network);

/// Writes the dual graph as Graphviz DOT (an undirected `graph`), each node labelled with its
/// name and variables, each edge with the shared variables. Render with `dot -Tsvg`.
void WriteDualGraphDot(const ConstraintNetwork& network, std::ostream& out);

/// Variable names in a compact form: "cup1.{x,y,z}@2, left.gamma@1".
std::string CompactVariableList(const ConstraintNetwork& network, const std::vector<int>& vars);

}  // namespace ctamp
