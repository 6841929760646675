#pragma once

// Convex hulls of collision meshes, with Qhull (the library every hull tool builds on).

#include "ctamp/robot/mesh.h"

namespace ctamp {

/// The convex hull of a mesh's vertices as a triangle mesh whose triangles face outwards
/// (counter-clockwise seen from outside). A flat or degenerate mesh (all vertices on a plane)
/// gets the hull of its vertices thickened by 1e-6 m, so that it still bounds them.
TriangleMesh ConvexHull(const TriangleMesh& mesh);

}  // namespace ctamp
