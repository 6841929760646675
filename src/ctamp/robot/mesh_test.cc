#include "ctamp/robot/mesh.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <fstream>
#include <string>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

namespace fs = std::filesystem;

/// A fresh folder under the test's temporary directory.
fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ctamp_mesh_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// An ASCII STL of the axis-aligned box [0, 1] x [0, 2] x [0, 3] (12 triangles).
void WriteBoxStl(const fs::path& file) {
  const double x[2] = {0, 1}, y[2] = {0, 2}, z[2] = {0, 3};
  const auto v = [&](int i) { return std::array<double, 3>{x[i & 1], y[(i >> 1) & 1], z[i >> 2]}; };
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::ofstream out(file);
  out << "solid box\n";
  for (const auto& f : faces) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (int k : f) {
      const auto p = v(k);
      out << "   vertex " << p[0] << " " << p[1] << " " << p[2] << "\n";
    }
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid box\n";
}

TEST(MeshTest, LoadsAnStlAndAppliesTheScale) {
  const fs::path dir = TempDir("stl");
  WriteBoxStl(dir / "box.stl");
  const TriangleMesh mesh = LoadMesh(dir / "box.stl", Eigen::Vector3d(0.5, 0.1, 2));
  EXPECT_EQ(mesh.triangles.size(), 12u);
  EXPECT_EQ(mesh.vertices.size(), 8u);  // identical vertices joined
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& v : mesh.vertices) hi = hi.cwiseMax(v);
  EXPECT_NEAR(hi.x(), 0.5, 1e-12);
  EXPECT_NEAR(hi.y(), 0.2, 1e-12);
  EXPECT_NEAR(hi.z(), 6.0, 1e-12);
}

TEST(MeshTest, LoadsAnObjWithQuadsAsTriangles) {
  const fs::path dir = TempDir("obj");
  std::ofstream(dir / "quad.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  const TriangleMesh mesh = LoadMesh(dir / "quad.obj", Eigen::Vector3d::Ones());
  EXPECT_EQ(mesh.triangles.size(), 2u);
}

TEST(MeshTest, RefusesMissingAndUnreadableFiles) {
  const fs::path dir = TempDir("bad");
  EXPECT_THROW(LoadMesh(dir / "none.stl", Eigen::Vector3d::Ones()), InputError);
  std::ofstream(dir / "junk.stl") << "this is not a mesh";
  try {
    LoadMesh(dir / "junk.stl", Eigen::Vector3d::Ones());
    FAIL() << "junk accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "junk.stl").string());
    EXPECT_EQ(e.field(), "mesh");
  }
}

TEST(MeshTest, ResolvesPackageUrisThroughPackagePathsAndRosPackagePath) {
  const fs::path dir = TempDir("resolve");
  fs::create_directories(dir / "ws" / "my_robot" / "meshes");
  std::ofstream(dir / "ws" / "my_robot" / "meshes" / "a.stl") << "x";
  const std::string uri = "package://my_robot/meshes/a.stl";
  const fs::path want = dir / "ws" / "my_robot" / "meshes" / "a.stl";

  // A folder holding the package, and the package folder itself.
  EXPECT_EQ(ResolveMeshUri(uri, dir, {.package_paths = {dir / "ws"}}), want);
  EXPECT_EQ(ResolveMeshUri(uri, dir, {.package_paths = {dir / "ws" / "my_robot"}}), want);

  // ROS_PACKAGE_PATH, and only when asked to.
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + (dir / "ws").string()).c_str(), 1);
  EXPECT_EQ(ResolveMeshUri(uri, dir, {}), want);
  EXPECT_EQ(ResolveMeshUri(uri, dir, {.use_ros_package_path = false}), fs::path());
  ::unsetenv("ROS_PACKAGE_PATH");

  // Missing: empty, with the candidates looked at.
  std::vector<fs::path> tried;
  EXPECT_EQ(ResolveMeshUri("package://other/a.stl", dir, {.package_paths = {dir / "ws"}}, &tried),
            fs::path());
  ASSERT_EQ(tried.size(), 1u);
  EXPECT_EQ(tried[0], dir / "ws" / "other" / "a.stl");

  // Relative to the URDF's folder, absolute, file://.
  EXPECT_EQ(ResolveMeshUri("ws/my_robot/meshes/a.stl", dir, {}), want);
  EXPECT_EQ(ResolveMeshUri(want.string(), "/elsewhere", {}), want);
  EXPECT_EQ(ResolveMeshUri("file://" + want.string(), "/elsewhere", {}), want);
}

}  // namespace
}  // namespace ctamp
