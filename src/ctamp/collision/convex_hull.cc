#include "ctamp/collision/convex_hull.h"

#include <libqhull_r/qhull_ra.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cstdio>
#include <utility>
#include <vector>

#include "ctamp/common/error.h"

// Qhull's C++ interface (libqhullcpp) does not compile as C++20, so this uses its reentrant C
// interface (libqhull_r), whose errors return through qh_new_qhull's exit code.

namespace ctamp {
namespace {

/// Qhull's hull of `points` (x, y, z triples), triangulated ("Qt"), with outward triangles.
/// @throws InputError when Qhull fails (a degenerate input).
TriangleMesh Hull(std::vector<double> points) {
  qhT qh_storage;
  qhT* qh = &qh_storage;
  std::FILE* sink = std::fopen("/dev/null", "w");  // Qhull's messages; our error says enough
  qh_zero(qh, sink);
  char command[] = "qhull Qt";
  const int status = qh_new_qhull(qh, 3, static_cast<int>(points.size() / 3), points.data(), False,
                                  command, nullptr, sink);
  TriangleMesh hull;
  if (status == 0) {
    std::vector<int> index(points.size() / 3, -1);  // input point -> hull vertex
    facetT* facet;
    FORALLfacets {
      if (!facet->good) continue;
      std::vector<int> tri;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) {
        const int id = qh_pointid(qh, vertex->point);
        if (index[id] < 0) {
          index[id] = static_cast<int>(hull.vertices.size());
          hull.vertices.emplace_back(points[3 * id], points[3 * id + 1], points[3 * id + 2]);
        }
        tri.push_back(index[id]);
      }
      if (tri.size() != 3) continue;
      // Qhull's vertex order does not give the orientation: make the triangle's normal agree
      // with the facet's outward normal.
      Eigen::Vector3i t(tri[0], tri[1], tri[2]);
      const Eigen::Vector3d n = (hull.vertices[t[1]] - hull.vertices[t[0]])
                                    .cross(hull.vertices[t[2]] - hull.vertices[t[0]]);
      if (n.dot(Eigen::Vector3d(facet->normal[0], facet->normal[1], facet->normal[2])) < 0) {
        std::swap(t[1], t[2]);
      }
      hull.triangles.push_back(t);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (sink != nullptr) std::fclose(sink);
  if (status != 0 || hull.triangles.empty()) {
    throw InputError("mesh", 0, "convex hull",
                     "Qhull cannot make a hull of it (exit code " + std::to_string(status) +
                         "): are its vertices degenerate?");
  }
  return hull;
}

}  // namespace

TriangleMesh ConvexHull(const TriangleMesh& mesh) {
  CTAMP_DEMAND(!mesh.vertices.empty());
  std::vector<double> points;
  points.reserve(3 * mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.insert(points.end(), {v.x(), v.y(), v.z()});
  // A flat mesh has no 3-D hull: thicken it along its plane's normal (the smallest principal
  // axis of the vertices), which still bounds every vertex.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) mean += v;
  mean /= static_cast<double>(mesh.vertices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& v : mesh.vertices) cov += (v - mean) * (v - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  constexpr double kThickness = 1e-6;  // metres: far below any collision tolerance
  if (mesh.vertices.size() < 4 || eig.eigenvalues()[0] < 1e-18 * (1 + eig.eigenvalues()[2])) {
    const Eigen::Vector3d n = eig.eigenvectors().col(0);
    for (const auto& v : mesh.vertices) {
      for (const double s : {-kThickness, kThickness}) {
        const Eigen::Vector3d p = v + s * n;
        points.insert(points.end(), {p.x(), p.y(), p.z()});
      }
    }
  }
  return Hull(std::move(points));
}

}  // namespace ctamp
