// Brings a checked model into the lantern frame at the working resolution.
// In: a welded, outward-oriented mesh in the model's own units and axes. Out: the mesh rotated so the chosen
// up axis is +Z, lowest point at z = 0, height 1 (metres), centred on the Z axis, decimated (Garland–Heckbert
// quadric edge collapses, core/decimate.h) or refined (longest-edge bisection, geometry kept exactly) to about
// the target triangle count, with the transform that maps model coordinates into that frame.
#pragma once
#include <Eigen/Core>
#include <string>

#include "core/mesh.h"
#include "core/result.h"

namespace sky {

struct PrepareParams {
  std::string up = "+y";  // ±x | ±y | ±z: the model axis that becomes the lantern's up (+Z)
  int targetTriangles = 20000;
  // The working resolution is reached when the count is within this fraction of the target; meshes outside
  // it are decimated (above) or refined (below).
  double tolerance = 0.2;
};

struct PrepareResult {
  Mesh mesh;                 // in the lantern frame
  // model → lantern frame: lantern = scale * (rotation * model) + offset
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1;
  Vec3 offset = Vec3::Zero();
  int inputTriangles = 0, workingTriangles = 0;
  std::string method;        // "decimated" | "refined" | "kept"
  double modelHeight = 0;    // extent along the up axis, model units
};

// The proper rotation (det +1) taking the named model axis to +Z; an error for anything but ±x|±y|±z.
Result<Eigen::Matrix3d> upRotation(const std::string& up);

// In: a checked mesh and the parameters. Out: the mesh in the lantern frame at the working resolution.
// Method: rigid rotation + uniform scale; quadric edge collapses (decimateMesh: lazy heap, link condition,
// normal guard, boundary vertices locked so holes keep their shape; it replaced OpenMesh's Decimater, 10×
// slower here, see decimate.h); refinement (OpenMesh half-edges) splits the longest edge at its midpoint
// until the count reaches the target, which never moves a point off the surface.
Result<PrepareResult> prepareMesh(const Mesh& model, const PrepareParams& params);

}  // namespace sky
