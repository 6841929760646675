#pragma once

// Coarse orientations, grasp types and the template frames built from them (§III-A, §IV-A,
// §V-B). Conventions (docs/CONVENTIONS.md):
//  * An object's frame has its origin at the centre of its base and its z axis along its
//    main axis, pointing out of the top.
//  * The object template frame O_p of a coarse orientation is a fixed rotation taking the
//    object's z axis to the world axis the symbol names (Oz1: +z, Oz2: -z, Ox1: +x, ...).
//  * The reference axis u_k of a coarse orientation is that signed world axis, so that
//    O_p^T u_k = z of the object for every orientation. Rotating by gamma about u_k is then
//    always a rotation about the object's own main axis, and the transfer constraint (2)
//    holds across a change of orientation between grasp and release.
//  * A TCP frame has its z axis along the approach direction (out of the palm).
//    The TCP template frame of grasp type g on an object in orientation o is
//    R_p = O_p(o) * G(g), with G(g) the TCP rotation in the object frame at grasp angle 0.

#include <Eigen/Geometry>
#include <optional>
#include <string_view>

namespace ctamp {

/// The six coarse object orientations of §III-A.
enum class Orientation { kOx1, kOx2, kOy1, kOy2, kOz1, kOz2 };

/// All six, in declaration order.
inline constexpr Orientation kAllOrientations[] = {Orientation::kOx1, Orientation::kOx2,
                                                   Orientation::kOy1, Orientation::kOy2,
                                                   Orientation::kOz1, Orientation::kOz2};

/// "Ox1", ..., "Oz2".
std::string_view ToString(Orientation o);
/// Parses "Ox1" ... "Oz2"; nullopt for anything else.
std::optional<Orientation> ParseOrientation(std::string_view text);

/// The object template frame O_p: the rotation taking the object's z axis to the named world
/// axis. Oz1 is the identity; Oz2 is a half turn about x; Ox1/Ox2 are ±π/2 about y;
/// Oy1/Oy2 are ∓π/2 about x.
Eigen::Matrix3d ObjectTemplateFrame(Orientation o);

/// The reference axis u_k (a signed world unit axis) of a coarse orientation.
Eigen::Vector3d ReferenceAxis(Orientation o);

/// Grasp types (§V-A, Fig. 6).
enum class GraspType { kTop, kSide, kBottom };

inline constexpr GraspType kAllGraspTypes[] = {GraspType::kTop, GraspType::kSide,
                                               GraspType::kBottom};

/// "top", "side", "bottom".
std::string_view ToString(GraspType g);
/// Parses "top", "side", "bottom"; nullopt for anything else.
std::optional<GraspType> ParseGraspType(std::string_view text);

/// G(g): the TCP rotation in the object frame at grasp angle 0.
///  top:    TCP above the object, approaching along -z (z_T = -z_O, x_T = x_O);
///  side:   TCP beside the object on its -x side, approaching along +x_O, thumb up
///          (z_T = x_O, x_T = z_O);
///  bottom: TCP below the object, approaching along +z (identity).
Eigen::Matrix3d GraspRotation(GraspType g);

/// R_p = O_p(o) * G(g): the TCP template frame for grasp g on an object in orientation o.
Eigen::Matrix3d TcpTemplateFrame(GraspType g, Orientation o);

/// Rotation by `angle` radians about the unit vector `axis`.
Eigen::Matrix3d Rotation(const Eigen::Vector3d& axis, double angle);

}  // namespace ctamp
