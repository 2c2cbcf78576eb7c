#include "tests/torch_doctest.h"

#include <string>

#include "dip/body/forward_kinematics.h"
#include "dip/body/skeleton.h"
#include "dip/data/retarget.h"
#include "dip/mocap/asf_amc.h"
#include "dip/mocap/bvh.h"
#include "dip/motion/pose_record.h"
#include "dip/motion/resample.h"

using namespace dip;

namespace {

const std::string kData = DIP_TEST_DATA "/mocap/";

// Horizontal speed (m/s) and height of the lowest sole point per frame.
void SoleTrack(const at::Tensor& pose, double fps, at::Tensor* height, at::Tensor* speed) {
  auto rest = SkeletonRestJoints(torch::kDouble);
  *height = SoleHeights(pose, rest);
  auto k = ForwardKinematics(pose, rest);
  // the foot joint of the lower foot stands in for the sole point's horizontal motion
  auto lz = k.joints.select(1, kLeftFoot).select(1, 2), rz = k.joints.select(1, kRightFoot).select(1, 2);
  auto low = torch::where((lz < rz).unsqueeze(-1), k.joints.select(1, kLeftFoot), k.joints.select(1, kRightFoot));
  auto other = torch::where((lz < rz).unsqueeze(-1), torch::roll(k.joints.select(1, kLeftFoot), -1, 0),
                            torch::roll(k.joints.select(1, kRightFoot), -1, 0));
  *speed = (other - low).narrow(1, 0, 2).norm(2, -1) * fps;
}

}  // namespace

TEST_CASE("retarget: a CMU walk keeps its feet on the floor and its bone lengths") {
  auto motion = ReadAsfAmc(kData + "16.asf", kData + "16_15_first300.amc", 120.0);
  REQUIRE(motion.NumFrames() == 300);
  auto rest = SkeletonRestJoints(torch::kDouble);
  auto r = Retarget(motion, rest);
  auto pose = ResamplePose(r.pose, r.fps, kMotionFps);
  CHECK(pose.size(0) == 100);
  at::Tensor height, speed;
  SoleTrack(pose, kMotionFps, &height, &speed);
  auto contact = speed.narrow(0, 0, pose.size(0) - 1) < 0.3;
  REQUIRE(contact.sum().item<int64_t>() > 20);  // a walk has many stance frames
  auto contact_h = height.narrow(0, 0, pose.size(0) - 1).masked_select(contact);
  CHECK(contact_h.abs().max().item<double>() < 0.05);
  // never deep below the floor
  CHECK(height.min().item<double>() > -0.05);
  // the pelvis stands at a plausible height and the walk moves forward ~1.2 m/s
  auto trans = pose.narrow(1, kTransOffset, 3);
  CHECK(trans.select(1, 2).mean().item<double>() == doctest::Approx(0.93).epsilon(0.08));
  const double dist = (trans[-1] - trans[0]).narrow(0, 0, 2).norm().item<double>();
  CHECK(dist / (99 / kMotionFps) == doctest::Approx(1.3).epsilon(0.35));
  // our bones keep the canonical lengths in every frame
  auto k = ForwardKinematics(pose, rest);
  for (int j = 1; j < kNumJoints; ++j) {
    const int p = JointParent(j);
    auto len = (k.joints.select(1, j) - k.joints.select(1, p)).norm(2, -1);
    CHECK((len - (rest[j] - rest[p]).norm()).abs().max().item<double>() < 1e-6);
  }
}

TEST_CASE("retarget: our bones point where the source bones point") {
  auto motion = ReadAsfAmc(kData + "16.asf", kData + "16_15_first10.amc", 120.0);
  auto rest = SkeletonRestJoints(torch::kDouble);
  auto r = Retarget(motion, rest);
  auto k = ForwardKinematics(r.pose, rest);
  // y-up -> z-up: (x, y, z) -> (x, -z, y)
  auto to_z_up = [](const mocap::Vec3& v) { return torch::tensor({v[0], -v[2], v[1]}, torch::kDouble); };
  const std::pair<int, const char*> bones[] = {{kLeftKnee, "lfemur"}, {kRightAnkle, "rtibia"},
                                               {kLeftElbow, "lhumerus"}, {kRightWrist, "rradius"}};
  for (int f = 0; f < motion.NumFrames(); ++f)
    for (const auto& [child, name] : bones) {
      const int s = motion.JointIndex(name);
      auto src_dir = to_z_up(mocap::Sub(motion.BoneEnd(f, s), motion.global_pos[f][s]));
      auto ours = k.joints[f][child] - k.joints[f][JointParent(child)];
      const double cos = torch::dot(src_dir / src_dir.norm(), ours / ours.norm()).item<double>();
      CHECK(cos > 0.99999);
    }
}

TEST_CASE("retarget: cgspeed BVH (arms down in its rest pose) is recognised and aligned") {
  auto motion = ReadBvh(kData + "75_18.bvh", 60.0);
  CHECK(DetectRetargetMap(motion).name == "cgspeed-bvh");
  auto rest = SkeletonRestJoints(torch::kDouble);
  auto r = Retarget(motion, rest);
  auto k = ForwardKinematics(r.pose, rest);
  // first frame: standing, arms hang down (elbows below shoulders), head on top
  CHECK(k.joints[0][kLeftElbow][2].item<double>() < k.joints[0][kLeftShoulder][2].item<double>() - 0.15);
  CHECK(k.joints[0][kHead][2].item<double>() > 1.4);
  auto sole = SoleHeights(r.pose, rest);
  CHECK(sole.narrow(0, 0, 10).abs().max().item<double>() < 0.05);
}

TEST_CASE("retarget: an unknown skeleton is refused with the file name") {
  MocapMotion m;
  m.source = "weird.bvh";
  m.fps = 30;
  m.joints.push_back({"Root", -1, {0, 0, 0}, {0, 0, 0}, 0.0});
  m.global_rot.push_back({mocap::Identity3()});
  m.global_pos.push_back({mocap::Vec3{0, 0, 0}});
  m.global_rot.push_back({mocap::Identity3()});
  m.global_pos.push_back({mocap::Vec3{0, 0, 0}});
  CHECK_THROWS_WITH(Retarget(m, SkeletonRestJoints(torch::kDouble)), doctest::Contains("weird.bvh"));
}
