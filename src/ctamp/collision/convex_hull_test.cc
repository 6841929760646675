#include "ctamp/collision/convex_hull.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace ctamp {
namespace {

/// Every vertex of `points` lies inside (or on) the hull: behind every outward triangle.
void ExpectInside(const TriangleMesh& hull, const std::vector<Eigen::Vector3d>& points) {
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[t[0]];
    const Eigen::Vector3d n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a).normalized();
    for (const auto& p : points) EXPECT_LE(n.dot(p - a), 1e-9);
  }
}

TEST(ConvexHullTest, HullOfACubeWithInnerPointsIsTheCube) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) mesh.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.1, 0.9);
  for (int i = 0; i < 50; ++i) mesh.vertices.emplace_back(u(rng), u(rng), u(rng));
  mesh.triangles.emplace_back(0, 1, 2);
  const TriangleMesh hull = ConvexHull(mesh);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  ExpectInside(hull, mesh.vertices);
  // Outward: the centre is behind every triangle, strictly.
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[t[0]];
    const Eigen::Vector3d n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a);
    EXPECT_LT(n.dot(Eigen::Vector3d(0.5, 0.5, 0.5) - a), 0);
  }
}

TEST(ConvexHullTest, AFlatMeshGetsAThinHullThatBoundsIt) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  const TriangleMesh hull = ConvexHull(mesh);
  EXPECT_GE(hull.triangles.size(), 12u);
  ExpectInside(hull, mesh.vertices);
  for (const auto& v : hull.vertices) EXPECT_LE(std::abs(v.z()), 1e-5);
}

}  // namespace
}  // namespace ctamp
