// Wavefront OBJ text of one mesh or of several named meshes (the lantern's pieces, one `o` per piece).
// In: meshes (metres) and a scale (1000 writes millimetres). Out: the file's text, `v` and `f` lines only,
// numbers as %.9g whatever the process locale.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "core/mesh.h"

namespace sky {

// One mesh; an `o objectName` line first when the name is not empty. Positions are multiplied by `scale`.
std::string writeObj(const Mesh& mesh, const std::string& objectName = "", double scale = 1.0);

// Several meshes in one file, each its own `o name`; face indices run on across objects, as OBJ requires.
std::string writeObjObjects(const std::vector<std::pair<std::string, Mesh>>& objects, double scale = 1.0);

}  // namespace sky
