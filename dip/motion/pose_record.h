#pragma once
// The paper's pose record (section 3.1): per frame 69 values,
//   [0:3)   global orientation, axis-angle (body frame -> world)
//   [3:66)  21 joint rotations, axis-angle, joints 1..21 in SMPL order (local to parent)
//   [66:69) translation: world position of the pelvis joint (our body's pelvis is the
//           origin of its rest pose, so this is simply where the pelvis is)
// A clip is S = 160 frames at 40 fps.
namespace dip {

constexpr int kPoseDim = 69;
constexpr int kClipFrames = 160;
constexpr double kMotionFps = 40.0;
constexpr int kTransOffset = 66;

}  // namespace dip
