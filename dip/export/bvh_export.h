#pragma once
// BVH export of our skeleton: the 22 SMPL joints with the rest offsets of the canonical
// body, y up as BVH expects (our z-up world is turned back: (x, y, z) -> (x, z, -y)).
// Imports in Blender with its default axes (forward -Z, up Y) standing on its z-up floor.
#include <ATen/core/Tensor.h>

#include <string>

namespace dip {

// pose [F, 69] pose records in our world; frames [first, last) (last < 0: to the end).
// Written to a temporary file and renamed. Throws std::runtime_error naming the path.
void ExportBvh(const std::string& path, const at::Tensor& pose, double fps, int64_t first = 0,
               int64_t last = -1);

// The inverse, for tests and re-import: reads a BVH written by ExportBvh.
at::Tensor ImportOurBvh(const std::string& path, double* fps = nullptr);

}  // namespace dip
