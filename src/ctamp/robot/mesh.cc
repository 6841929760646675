#include "ctamp/robot/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cstdlib>
#include <string_view>
#include <system_error>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

/// The folders of ROS_PACKAGE_PATH, in order.
std::vector<std::filesystem::path> RosPackagePath() {
  std::vector<std::filesystem::path> dirs;
  const char* env = std::getenv("ROS_PACKAGE_PATH");
  if (env == nullptr) return dirs;
  std::string_view rest(env);
  while (!rest.empty()) {
    const std::size_t colon = rest.find(':');
    const std::string_view dir = rest.substr(0, colon);
    if (!dir.empty()) dirs.emplace_back(std::string(dir));
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return dirs;
}

bool IsFile(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}

}  // namespace

std::filesystem::path ResolveMeshUri(const std::string& uri, const std::filesystem::path& urdf_dir,
                                     const MeshPathOptions& options,
                                     std::vector<std::filesystem::path>* tried) {
  std::vector<std::filesystem::path> candidates;
  constexpr std::string_view kPackage = "package://";
  constexpr std::string_view kFile = "file://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const std::size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    std::vector<std::filesystem::path> roots = options.package_paths;
    if (options.use_ros_package_path) {
      for (const auto& d : RosPackagePath()) roots.push_back(d);
    }
    for (const auto& root : roots) {
      candidates.push_back(root / package / inside);
      if (root.filename() == package ||
          (root.filename().empty() && root.parent_path().filename() == package)) {
        candidates.push_back(root / inside);
      }
    }
  } else if (uri.rfind(kFile, 0) == 0) {
    candidates.emplace_back(uri.substr(kFile.size()));
  } else {
    const std::filesystem::path p(uri);
    candidates.push_back(p.is_absolute() ? p : urdf_dir / p);
  }
  if (tried != nullptr) *tried = candidates;
  for (const auto& c : candidates) {
    if (IsFile(c)) return c.lexically_normal();
  }
  return {};
}

TriangleMesh LoadMesh(const std::filesystem::path& file, const Eigen::Vector3d& scale) {
  RequireInputFile(file, "mesh");
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                           aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw InputError(file.string(), 0, "mesh",
                     std::string("cannot be read: ") + importer.GetErrorString());
  }
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      const aiVector3D& p = in->mVertices[v];
      mesh.vertices.emplace_back(Eigen::Vector3d(p.x, p.y, p.z).cwiseProduct(scale));
    }
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines (aiProcess_SortByPType)
      mesh.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                  base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh.triangles.empty()) {
    throw InputError(file.string(), 0, "mesh", "holds no triangle");
  }
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) throw InputError(file.string(), 0, "mesh", "has a non-finite vertex");
  }
  const int n = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    if ((t.array() < 0).any() || (t.array() >= n).any()) {
      throw InputError(file.string(), 0, "mesh", "a face refers to a vertex it does not have");
    }
  }
  return mesh;
}

}  // namespace ctamp
