// The paper model as plain data: flattened pieces and the seams between them.
// Produced by strips + unfold (issue 5), consumed by physics (area of the paper actually built), layout
// (tabs, labels, packing) and the exporters. Lengths in metres at the final size.
#pragma once
#include <string>
#include <vector>

#include "core/mesh.h"

namespace sky {

// One piece of paper: the same vertices on the lantern (3D) and on the paper (2D, isometric: every triangle
// has the same edge lengths in both). `triangles` index both position arrays and are counter-clockwise in 2D.
struct Piece {
  std::string name;                 // "A1", "A2", ... (printed inside the piece)
  std::vector<Vec3> positions3d;    // on the lantern, metres at the final size
  std::vector<Vec2> positions2d;    // on the paper, metres, in the piece's own frame (layout places it)
  std::vector<Triangle> triangles;
  std::vector<int> outline;         // the boundary as a vertex cycle, counter-clockwise in 2D
  // For each outline edge i (outline[i] -> outline[i+1 mod n]): the seam it belongs to, or -1 where the
  // edge lies on the ring (the lantern's opening, glued around the bamboo frame).
  std::vector<int> outlineSeam;
};

// Where two pieces are glued: a chain of outline edges on each, carrying the same 3D points.
struct Seam {
  int id = 0;                   // printed on both sides of the seam
  int pieceA = -1, pieceB = -1; // pieceA carries the glue tab (chosen by layout when -1 is not yet decided)
  double length = 0;            // metres, the same on both sides
};

struct PieceSet {
  std::vector<Piece> pieces;
  std::vector<Seam> seams;
};

}  // namespace sky
