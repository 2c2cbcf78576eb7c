#pragma once
// Floor height from the geometry: the lowest height with a large area of horizontal,
// upward-facing triangles.
#include "engine/scene/scene.h"

namespace engine {

// World z of the floor. Area-weighted histogram (1 cm bins) of triangles whose normal is
// within ~25 degrees of +z; the floor is the lowest bin holding at least a quarter of the
// largest bin's area. If the winding gives no upward area, |normal z| is used; with no
// horizontal triangles at all, the lowest vertex.
float DetectFloorHeight(const Scene& scene);

}  // namespace engine
