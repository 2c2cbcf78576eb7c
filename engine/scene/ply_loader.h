#pragma once
// Stanford PLY (ascii, binary little- and big-endian): the format of PROX and Replica scans.
#include <string>

#include "engine/scene/scene.h"

namespace engine {

// Reads the "vertex" element (x, y, z; red, green, blue if present) and the "face" element
// (a vertex_indices / vertex_index list; polygons are fanned into triangles) as a single
// object named after the file. Scans are oriented surfaces, so the object uses the
// kFacing inside rule. Coordinates stay in the file's frame (scans: z up). Throws
// std::runtime_error naming the file, the line where it applies, and the reason.
Scene LoadPly(const std::string& path);

}  // namespace engine
