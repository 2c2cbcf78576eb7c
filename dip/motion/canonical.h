#pragma once
// Canonical clips (section 3.3): in the reference frame the pelvis is above the origin,
// the body faces +y (x from the left to the right hip) and z is up. One deliberate
// difference from the paper: the pelvis keeps its height above the floor (z = 0 is the
// floor, as in our world) instead of being moved to z = 0, so the prior learns where the
// floor is (floor contact, seat heights, lying). A canonical clip is placed in the world
// by a horizontal translation (plus the floor height) and a rotation about z, exactly
// invertibly.
#include <ATen/core/Tensor.h>

namespace dip {

// world = Rz(yaw) * canonical + translation
struct Placement {
  double yaw = 0.0;                       // radians about +z
  double translation[3] = {0.0, 0.0, 0.0};
};

// The placement of the body frame at `frame` of `pose` [F, 69]: the pelvis position on the
// floor (x, y of the pelvis, z = floor_height) and the heading from the hips (needs the
// rest joints [22,3] for the hip positions).
Placement BodyPlacement(const at::Tensor& pose, int64_t frame, const at::Tensor& rest_joints,
                        double floor_height = 0.0);

// Moves pose records [..., 69] by a placement (world = Rz * p + t), or back.
at::Tensor PlacePose(const at::Tensor& pose, const Placement& placement);
at::Tensor UnplacePose(const at::Tensor& pose, const Placement& placement);

struct CanonicalClip {
  at::Tensor pose;      // [F, 69] canonical
  Placement placement;  // PlacePose(pose, placement) gives back the input
};

// Canonicalises pose [F, 69] with respect to its frame `frame` (default: the first).
CanonicalClip Canonicalize(const at::Tensor& pose, const at::Tensor& rest_joints, int64_t frame = 0);

}  // namespace dip
