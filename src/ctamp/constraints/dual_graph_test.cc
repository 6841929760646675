#include "ctamp/constraints/dual_graph.h"

#include <gtest/gtest.h>

#include <sstream>

#include "ctamp/constraints/build_network.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"

namespace ctamp {
namespace {

Scene TwoCupScene() {
  Scene scene;
  scene.name = "two_cups";
  Location table;
  table.name = "table";
  table.X_WL.translation() = Eigen::Vector3d(0.7, 0, 0.8);
  table.half_size = Eigen::Vector2d(0.3, 0.5);
  scene.locations = {table};
  for (const char* name : {"cup1", "cup2"}) {
    MovableObject cup;
    cup.name = name;
    cup.radius = 0.04;
    cup.height = 0.1;
    cup.grasps[static_cast<int>(GraspType::kTop)] = GraspParams{.delta = 0.2, .epsilon = 0.01};
    cup.stackable = true;
    cup.stack_height = 0.02;
    cup.initial_location = "table";
    cup.X_WO.translation() = Eigen::Vector3d(0.6, name[3] == '1' ? 0.2 : -0.2, 0.8);
    scene.objects.push_back(cup);
  }
  return scene;
}

int NodeIndex(const DualGraph& g, const std::string& name) {
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    if (g.nodes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string EdgeLabel(const ConstraintNetwork& net, const DualGraph& g, const std::string& a,
                      const std::string& b) {
  const int ia = NodeIndex(g, a), ib = NodeIndex(g, b);
  for (const DualGraph::Edge& e : g.edges) {
    if ((e.a == ia && e.b == ib) || (e.a == ib && e.b == ia)) {
      return CompactVariableList(net, e.vars);
    }
  }
  return "";
}

TEST(DualGraphTest, PickPlaceHasTheTopologyOfFigure10) {
  const Scene scene = TwoCupScene();
  const Sequence seq = ParseSequence(
      "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\n", "t.txt", scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  const DualGraph g = BuildDualGraph(net);
  ASSERT_EQ(g.nodes.size(), 6u);
  // Fig. 10: C_T(2) joins the two kinematic constraints through the TCP angles, each C_K joins
  // its grasp constraint through the TCP position; C_P(2) hangs on C_G(2) through the cup.
  EXPECT_EQ(EdgeLabel(net, g, "C_T(2)", "C_K(1)"), "left.gamma@1");
  EXPECT_EQ(EdgeLabel(net, g, "C_T(2)", "C_K(2)"), "left.gamma@2");
  EXPECT_EQ(EdgeLabel(net, g, "C_G(1)", "C_K(1)"), "left.{x,y,z}@1");
  EXPECT_EQ(EdgeLabel(net, g, "C_G(2)", "C_K(2)"), "left.{x,y,z}@2");
  EXPECT_EQ(EdgeLabel(net, g, "C_G(2)", "C_P(2)"), "cup1.{x,y,z}@2");
  EXPECT_EQ(EdgeLabel(net, g, "C_G(1)", "C_G(2)"), "");  // cup1@0 is fixed
  EXPECT_EQ(g.edges.size(), 5u);
  // C_G(1) only holds the TCP: the initial pose of the cup is fixed.
  EXPECT_EQ(CompactVariableList(net, g.nodes[NodeIndex(g, "C_G(1)")].vars), "left.{x,y,z}@1");
}

TEST(DualGraphTest, StackConnectsThePickPlaceSubgraphsButNotThroughK) {
  const Scene scene = TwoCupScene();
  const Sequence seq = ParseSequence(
      "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\n"
      "pick left_hand top Oz1 cup2\nstack left_hand top cup1 Oz1 cup2\n",
      "t.txt", scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  const DualGraph g = BuildDualGraph(net);
  ASSERT_GE(NodeIndex(g, "C_S(4)"), 0);
  EXPECT_EQ(EdgeLabel(net, g, "C_S(4)", "C_P(2)"), "cup1.{x,y,z}@2");
  EXPECT_EQ(EdgeLabel(net, g, "C_S(4)", "C_T(2)"), "cup1.gamma@2");
  EXPECT_EQ(EdgeLabel(net, g, "C_S(4)", "C_T(4)"), "cup2.gamma@4");
  for (int v : g.nodes[NodeIndex(g, "C_S(4)")].vars) {
    EXPECT_NE(net.variables[v].name, "k@stack4");
  }
}

TEST(DualGraphTest, DotNamesEveryNodeAndLabelsEdges) {
  const Scene scene = TwoCupScene();
  const Sequence seq = ParseSequence(
      "pick left_hand top Oz1 cup1\nplace left_hand top table Oz1 cup1\n", "t.txt", scene);
  const ConstraintNetwork net = BuildNetwork(scene, seq);
  std::ostringstream out;
  WriteDualGraphDot(net, out);
  const std::string dot = out.str();
  EXPECT_EQ(dot.rfind("graph dual_constraint_graph {", 0), 0u);
  EXPECT_EQ(dot.substr(dot.size() - 2), "}\n");
  for (const char* node : {"\"C_G(1)\" [label=", "\"C_K(2)\" [label=", "\"C_P(2)\" [label="}) {
    EXPECT_NE(dot.find(node), std::string::npos) << node;
  }
  EXPECT_NE(dot.find("\"C_T(2)\" -- \"C_K(2)\" [label=\"left.gamma@2\"]"), std::string::npos)
      << dot;
  size_t edges = 0;
  for (size_t p = dot.find(" -- "); p != std::string::npos; p = dot.find(" -- ", p + 1)) ++edges;
  EXPECT_EQ(edges, 5u);
}

}  // namespace
}  // namespace ctamp
