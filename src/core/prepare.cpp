#include "core/prepare.h"

#include <Eigen/Geometry>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <cmath>
#include <queue>

#include "core/decimate.h"

namespace sky {
namespace {

// Double precision points: the lantern frame is small (height 1) and the later solves want exact input.
struct DoubleTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};
using OpenMeshT = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

// Builds the half-edge mesh; counts the faces OpenMesh refuses (complex edges), which the caller reports.
int toOpenMesh(const Mesh& mesh, OpenMeshT& out) {
  std::vector<OpenMeshT::VertexHandle> handles;
  handles.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions) handles.push_back(out.add_vertex(OpenMeshT::Point(p.x(), p.y(), p.z())));
  int refused = 0;
  for (const Triangle& t : mesh.triangles) {
    auto face = out.add_face(handles[t[0]], handles[t[1]], handles[t[2]]);
    if (!face.is_valid()) ++refused;
  }
  return refused;
}

Mesh fromOpenMesh(OpenMeshT& in) {
  in.garbage_collection();
  Mesh mesh;
  mesh.positions.reserve(in.n_vertices());
  for (auto v : in.vertices()) {
    const auto& p = in.point(v);
    mesh.positions.emplace_back(p[0], p[1], p[2]);
  }
  mesh.triangles.reserve(in.n_faces());
  for (auto f : in.faces()) {
    Triangle t;
    int k = 0;
    for (auto v : in.fv_range(f)) t[k++] = v.idx();
    mesh.triangles.push_back(t);
  }
  return mesh;
}

// Longest edge first: bisection of the longest edge keeps triangles no worse than they were (Rivara) and,
// splitting at midpoints, keeps every point on the original surface.
void refineTo(OpenMeshT& om, int target) {
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry> heap;
  auto lengthOf = [&](OpenMeshT::EdgeHandle e) { return om.calc_edge_sqr_length(e); };
  for (auto e : om.edges()) heap.push({lengthOf(e), e.idx()});
  while (static_cast<int>(om.n_faces()) < target && !heap.empty()) {
    auto [length, index] = heap.top();
    heap.pop();
    OpenMeshT::EdgeHandle edge(index);
    if (lengthOf(edge) != length) continue;  // stale: this edge was split since
    auto h = om.halfedge_handle(edge, 0);
    OpenMeshT::Point middle = 0.5 * (om.point(om.from_vertex_handle(h)) + om.point(om.to_vertex_handle(h)));
    auto vertex = om.split(edge, middle);
    for (auto e : om.ve_range(vertex)) heap.push({lengthOf(e), e.idx()});
    // The far edges of the split triangles keep their length and are still in the heap.
  }
}

}  // namespace

Result<Eigen::Matrix3d> upRotation(const std::string& up) {
  using Eigen::AngleAxisd;
  const double quarter = M_PI / 2;
  if (up == "+z" || up == "z") return Eigen::Matrix3d(Eigen::Matrix3d::Identity());
  if (up == "-z") return Eigen::Matrix3d(AngleAxisd(M_PI, Vec3::UnitX()).toRotationMatrix());
  if (up == "+y" || up == "y") return Eigen::Matrix3d(AngleAxisd(quarter, Vec3::UnitX()).toRotationMatrix());
  if (up == "-y") return Eigen::Matrix3d(AngleAxisd(-quarter, Vec3::UnitX()).toRotationMatrix());
  if (up == "+x" || up == "x") return Eigen::Matrix3d(AngleAxisd(-quarter, Vec3::UnitY()).toRotationMatrix());
  if (up == "-x") return Eigen::Matrix3d(AngleAxisd(quarter, Vec3::UnitY()).toRotationMatrix());
  return badArgument("unknown up axis '" + up + "': use one of +x, -x, +y, -y, +z, -z");
}

Result<PrepareResult> prepareMesh(const Mesh& model, const PrepareParams& params) {
  if (model.triangles.empty() || model.positions.empty()) return invalidInput("the model has no triangles");
  if (params.targetTriangles < 4) return badArgument("the target triangle count must be at least 4");
  auto rotation = upRotation(params.up);
  if (!rotation) return rotation.error();

  PrepareResult result;
  result.rotation = rotation.value();
  result.inputTriangles = model.triangleCount();
  Mesh mesh;
  mesh.triangles = model.triangles;
  mesh.positions.reserve(model.positions.size());
  for (const Vec3& p : model.positions) mesh.positions.push_back(result.rotation * p);
  BoundingBox box = boundingBox(mesh);
  result.modelHeight = box.extent().z();
  if (!(result.modelHeight > 0) || !std::isfinite(result.modelHeight))
    return invalidInput("the model is flat along the up axis '" + params.up + "': choose another up axis");
  result.scale = 1.0 / result.modelHeight;
  // Centred on the Z axis so that the cut, the ring and the report read naturally about the lantern's axis.
  Vec3 pivot(0.5 * (box.min.x() + box.max.x()), 0.5 * (box.min.y() + box.max.y()), box.min.z());
  result.offset = -result.scale * pivot;
  for (Vec3& p : mesh.positions) p = result.scale * p + result.offset;

  const int target = params.targetTriangles;
  const int count = mesh.triangleCount();
  if (count > target * (1 + params.tolerance)) {
    DecimateParams decimateParams;
    decimateParams.targetTriangles = target;
    auto decimated = decimateMesh(mesh, decimateParams);
    if (!decimated) return decimated.error();
    mesh = std::move(decimated->mesh);
    result.method = "decimated";
  } else if (count < target * (1 - params.tolerance)) {
    OpenMeshT om;
    int refused = toOpenMesh(mesh, om);
    if (refused > 0)
      return invalidInput("the mesh has " + std::to_string(refused) +
                          " faces on non-manifold edges; it must be repaired before it can be resampled");
    refineTo(om, target);
    result.method = "refined";
    mesh = fromOpenMesh(om);
  } else {
    result.method = "kept";
  }
  // Decimation can move the lowest point a hair above 0; keep the frame exact.
  double lowest = boundingBox(mesh).min.z();
  for (Vec3& p : mesh.positions) p.z() -= lowest;
  result.offset.z() -= lowest;
  result.workingTriangles = mesh.triangleCount();
  result.mesh = std::move(mesh);
  return result;
}

}  // namespace sky
