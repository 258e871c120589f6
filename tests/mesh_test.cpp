// The mesh measures on shapes with known answers.
#include <gtest/gtest.h>

#include "core/mesh.h"

namespace {

sky::Mesh unitCube() {
  sky::Mesh mesh;
  for (int i = 0; i < 8; ++i) mesh.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  // Outward-facing quads split into triangles.
  int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& q : quads) {
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

TEST(Mesh, CubeMeasures) {
  sky::Mesh cube = unitCube();
  EXPECT_NEAR(sky::surfaceArea(cube), 6.0, 1e-12);
  EXPECT_NEAR(sky::signedVolume(cube), 1.0, 1e-12);
  auto topology = sky::edgeTopology(cube);
  EXPECT_EQ(topology.edges.size(), 18u);
  for (const auto& faces : topology.edgeTriangles) EXPECT_EQ(faces.size(), 2u);
  EXPECT_TRUE(sky::boundaryLoops(cube, topology).empty());
  std::vector<int> component;
  EXPECT_EQ(sky::connectedComponents(cube, topology, component), 1);
}

TEST(Mesh, OpenBoxHasOneBoundaryLoop) {
  sky::Mesh cube = unitCube();
  cube.triangles.erase(cube.triangles.begin(), cube.triangles.begin() + 2);  // drop the bottom (z = 0)
  auto topology = sky::edgeTopology(cube);
  auto loops = sky::boundaryLoops(cube, topology);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 4u);
  EXPECT_NEAR(sky::surfaceArea(cube), 5.0, 1e-12);
}

}  // namespace
