#pragma once

// Collision meshes of a URDF (`<mesh filename="package://pkg/meshes/link1.stl" scale="..."/>`):
// where a mesh URI points, resolved as ROS tools do, and the mesh read with assimp. assimp is
// a private dependency of this file: no other module sees it.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace ctamp {

/// A triangle mesh, in the frame of the file it was read from, scaled, in metres.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  /// Indices into `vertices`, three per triangle.
  std::vector<Eigen::Vector3i> triangles;
};

/// Where `package://` mesh URIs are looked up.
struct MeshPathOptions {
  /// Folders searched first, in order (`--package-path`): each either holds the package's
  /// folder (`DIR/pkg/...`) or is that folder itself (its last component is `pkg`).
  std::vector<std::filesystem::path> package_paths;
  /// Then the folders of the ROS_PACKAGE_PATH environment variable (colon-separated), the ROS
  /// convention, searched the same way.
  bool use_ros_package_path = true;
};

/// The file a URDF mesh URI names: `package://pkg/rest` in the package folders of `options`;
/// `file:///abs/path`; an absolute path; a relative path from `urdf_dir`.
/// @return the resolved path, or an empty path when no candidate exists; `tried` (optional)
///         receives the candidates looked at, for the message.
std::filesystem::path ResolveMeshUri(const std::string& uri, const std::filesystem::path& urdf_dir,
                                     const MeshPathOptions& options,
                                     std::vector<std::filesystem::path>* tried = nullptr);

/// Reads every mesh of a file (STL, OBJ, DAE and the other formats assimp reads), with node
/// transforms (and a COLLADA file's unit) applied and faces triangulated, then scales the
/// vertices by `scale` (the URDF's per-axis scale). A COLLADA file's up axis is ignored, as
/// ROS tools do: vertices are in the link's frame.
/// @throws InputError(file, 0, "mesh", ...) when the file cannot be read, holds no triangle,
///         or has non-finite vertices.
TriangleMesh LoadMesh(const std::filesystem::path& file, const Eigen::Vector3d& scale);

}  // namespace ctamp
