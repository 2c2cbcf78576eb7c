// BVH reader and writer: channel orders, End Sites, units, cgspeed quirks, the round trip
// write -> read, and error messages.
#include "tests/error_of.h"
#include "tests/temp_files.h"
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "dip/mocap/asf_amc.h"
#include "dip/mocap/bvh.h"

using namespace dip;
using mocap::Mat3;
using mocap::Vec3;

namespace {

const std::string kDir = std::string(DIP_TEST_DATA) + "/mocap/";
constexpr double kDeg = 3.14159265358979323846 / 180.0;

using dip_test::Remember;

std::filesystem::path TempPath(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("dip_test_mocap_bvh_" + std::to_string(::getpid()) + "_" + name);
  Remember(path.string());
  return path;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = TempPath(name);
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

double Dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

double MaxDiff(const Mat3& a, const Mat3& b) {
  double d = 0;
  for (int i = 0; i < 9; ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

using dip_test::ErrorOf;

// Largest position and rotation difference between two motions, joints matched by name.
std::pair<double, double> Compare(const MocapMotion& a, const MocapMotion& b) {
  REQUIRE(a.NumFrames() == b.NumFrames());
  REQUIRE(a.NumJoints() == b.NumJoints());
  double pos = 0, rot = 0;
  for (int j = 0; j < a.NumJoints(); ++j) {
    const int k = b.JointIndex(a.joints[j].name);
    REQUIRE(k >= 0);
    for (int f = 0; f < a.NumFrames(); ++f) {
      pos = std::max(pos, Dist(a.global_pos[f][j], b.global_pos[f][k]));
      pos = std::max(pos, Dist(a.BoneEnd(f, j), b.BoneEnd(f, k)));
      rot = std::max(rot, MaxDiff(a.global_rot[f][j], b.global_rot[f][k]));
    }
  }
  return {pos, rot};
}

// Two joints; the child's lines start in column 0; CRLF endings. Frame Time 0.5 s.
const char* kTinyBvh =
    "HIERARCHY\r\nROOT Hips\r\n{\r\n\tOFFSET 0 0 0\r\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\r\n"
    "\tJOINT Arm\r\n\t{\r\nOFFSET 1 0 0\r\nCHANNELS 3 Zrotation Xrotation Yrotation\r\n"
    "\t\tEnd Site\r\n\t\t{\r\n\t\t\tOFFSET 0 2 0\r\n\t\t}\r\n\t}\r\n}\r\n"
    "MOTION\r\nFrames: 4\r\nFrame Time: 0.5\r\n"
    "0 0 0 0 0 0 0 0 0\r\n"
    "10 20 30 90 0 0 0 90 0\r\n"
    "0 0 0 90 90 0 0 0 0\r\n"
    "0 0 0 0 0 0 90 90 0\r\n";

}  // namespace

TEST_CASE("mocap bvh: channel orders, End Site and positions of a hand-made file") {
  const MocapMotion m = ReadBvh(WriteTemp("tiny.bvh", kTinyBvh), 0.0, 1.0);
  REQUIRE(m.NumFrames() == 4);
  REQUIRE(m.NumJoints() == 2);
  CHECK(m.fps == 2.0);
  CHECK(m.joints[1].parent == 0);
  CHECK(m.joints[0].bone_length == doctest::Approx(1.0));
  CHECK(m.joints[1].bone_length == doctest::Approx(2.0));
  CHECK(Dist(m.joints[1].bone_dir, {0, 1, 0}) < 1e-12);
  // Rest: positions are the sums of offsets, rotations identity.
  CHECK(Dist(m.global_pos[0][1], {1, 0, 0}) < 1e-12);
  CHECK(Dist(m.BoneEnd(0, 1), {1, 2, 0}) < 1e-12);
  CHECK(MaxDiff(m.global_rot[0][1], mocap::Identity3()) < 1e-12);
  // Frame 2: root at (10,20,30) turned 90 deg about z, arm Rx(90).
  CHECK(Dist(m.global_pos[1][0], {10, 20, 30}) < 1e-12);
  CHECK(Dist(m.global_pos[1][1], {10, 21, 30}) < 1e-12);
  CHECK(Dist(m.BoneEnd(1, 1), {10, 21, 32}) < 1e-12);
  // Frame 3: root Zrotation Yrotation = Rz(90) Ry(90) (listed order), so the arm is at -z.
  CHECK(Dist(m.global_pos[2][1], {0, 0, -1}) < 1e-12);
  // Frame 4: arm Zrotation Xrotation = Rz(90) Rx(90): its end goes to +z.
  CHECK(Dist(m.BoneEnd(3, 1), {1, 0, 2}) < 1e-12);
  // fps override and scale.
  const MocapMotion scaled = ReadBvh(WriteTemp("tiny.bvh", kTinyBvh), 60.0, 0.5);
  CHECK(scaled.fps == 60.0);
  CHECK(Dist(scaled.global_pos[1][1], {5, 10.5, 15}) < 1e-12);
}

TEST_CASE("mocap bvh: cgspeed 14_31 hierarchy, units, mixed channel orders") {
  const MocapMotion m = ReadBvh(kDir + "14_31_first10.bvh");
  REQUIRE(m.NumFrames() == 10);
  REQUIRE(m.NumJoints() == 31);
  CHECK(m.fps == 120.0);
  CHECK(m.joints[0].name == "Hips");
  CHECK(m.joints[m.JointIndex("LeftElbow")].parent == m.JointIndex("LeftShoulder"));
  CHECK(m.joints[m.JointIndex("RThumb")].parent == m.JointIndex("RightWrist"));
  // Hips position 17.6489 units up = 0.996 m; LeftKnee offset 2.57139 -7.06484 0.
  CHECK(m.global_pos[0][0][1] == doctest::Approx(17.6489 * kCmuBvhMetresPerUnit).epsilon(1e-9));
  const Vec3 knee = m.joints[m.JointIndex("LeftKnee")].offset;
  CHECK(knee[1] == doctest::Approx(-7.06484 * kCmuBvhMetresPerUnit).epsilon(1e-12));
  // LHipJoint has a zero offset: its bone goes to LeftHip. LeftToe's bone is its End Site.
  const MocapJoint& hipjoint = m.joints[m.JointIndex("LHipJoint")];
  CHECK(Dist(mocap::Scale(hipjoint.bone_dir, hipjoint.bone_length),
             m.joints[m.JointIndex("LeftHip")].offset) < 1e-12);
  CHECK(m.joints[m.JointIndex("LeftToe")].bone_length == doctest::Approx(1.10139 * kCmuBvhMetresPerUnit));
  CHECK(m.joints[0].bone_length == 0.0);
  const int hip = m.JointIndex("LeftHip"), toe = m.JointIndex("LeftToe");
  for (int f = 0; f < m.NumFrames(); ++f) {
    CHECK(m.global_pos[f][toe][1] < m.global_pos[f][hip][1] - 0.5);
    for (int j = 0; j < m.NumJoints(); ++j) CHECK(mocap::OrthonormalityError(m.global_rot[f][j]) < 1e-12);
  }
}

TEST_CASE("mocap bvh: full 75_18 high sit at 60 Hz, root 1.0 -> 0.5 -> 1.0 m") {
  const MocapMotion m = ReadBvh(kDir + "75_18.bvh", 60.0);
  REQUIRE(m.NumFrames() == 303);
  CHECK(m.fps == 60.0);
  double lowest = 1e9, lowest_end = 1e9;
  for (int f = 0; f < m.NumFrames(); ++f) {
    lowest = std::min(lowest, m.global_pos[f][0][1]);
    for (int j = 0; j < m.NumJoints(); ++j) lowest_end = std::min(lowest_end, m.BoneEnd(f, j)[1]);
  }
  CHECK(m.global_pos[0][0][1] == doctest::Approx(1.0).epsilon(0.03));
  CHECK(m.global_pos[302][0][1] == doctest::Approx(1.0).epsilon(0.03));
  CHECK(lowest == doctest::Approx(0.5).epsilon(0.06));
  CHECK(lowest_end > -0.03);  // the feet stay on the floor
  CHECK(lowest_end < 0.05);
  // The header's own frame time says 120 Hz.
  CHECK(ReadBvh(kDir + "75_18.bvh").fps == 120.0);
}

TEST_CASE("mocap bvh: write -> read round trip of a cgspeed file and of an ASF motion") {
  const MocapMotion original = ReadBvh(kDir + "14_31_first10.bvh");
  const std::string path = TempPath("roundtrip.bvh").string();
  WriteBvh(path, ToBvhClip(original));
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  const MocapMotion back = ReadBvh(path, 0.0, 1.0);
  CHECK(back.fps == 120.0);
  for (int j = 0; j < original.NumJoints(); ++j) CHECK(back.joints[j].name == original.joints[j].name);
  auto [pos, rot] = Compare(original, back);
  CHECK(pos < 1e-5);
  CHECK(rot < 1e-5);

  const MocapMotion asf = ReadAsfAmc(kDir + "16.asf", kDir + "16_15_first10.amc", 120.0);
  WriteBvh(path, ToBvhClip(asf));  // replaces the file
  std::tie(pos, rot) = Compare(asf, ReadBvh(path, 0.0, 1.0));
  CHECK(pos < 1e-5);
  CHECK(rot < 1e-5);
  // In memory the conversion is exact.
  std::tie(pos, rot) = Compare(asf, ToMocapMotion(ToBvhClip(asf), "memory"));
  CHECK(pos < 1e-12);
  CHECK(rot < 1e-12);
}

TEST_CASE("mocap bvh: random hierarchies and rotations round trip, gimbal lock included") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    BvhClip clip;
    clip.fps = trial == 0 ? 29.97 : 30.0;
    const int n = 3 + trial * 3;
    for (int j = 0; j < n; ++j) {
      clip.names.push_back("j" + std::to_string(j));
      clip.parents.push_back(j == 0 ? -1 : static_cast<int>(rng() % j));
      clip.offsets.push_back({0.4 * u(rng), 0.4 * u(rng), 0.4 * u(rng)});
      clip.end_sites.push_back({0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)});
    }
    for (int f = 0; f < 6; ++f) {
      clip.root_position.push_back({u(rng), 1 + u(rng), u(rng)});
      std::vector<Mat3> rots;
      for (int j = 0; j < n; ++j) {
        const int axes[3] = {2, 0, 1};
        double angles[3] = {3 * u(rng), 1.5 * u(rng), 3 * u(rng)};
        if (f == 1) angles[1] = 90 * kDeg;  // exact gimbal lock
        if (f == 2) angles[1] = -90 * kDeg;
        if (f == 3) angles[1] = 90 * kDeg - 1e-4;  // nearly locked
        rots.push_back(mocap::EulerListedOrder(axes, angles, 3));
      }
      clip.local_rot.push_back(rots);
    }
    const std::string path = TempPath("random.bvh").string();
    WriteBvh(path, clip);
    const MocapMotion back = ReadBvh(path, 0.0, 1.0);
    const auto [pos, rot] = Compare(ToMocapMotion(clip, "memory"), back);
    CHECK(pos < 1e-5);
    CHECK(rot < 1e-5);
    CHECK(back.fps == doctest::Approx(clip.fps).epsilon(1e-7));
  }
}

TEST_CASE("mocap bvh: writer rejects bad clips and leaves no file") {
  BvhClip clip;
  clip.names = {"root", "child"};
  clip.parents = {-1, 0};
  clip.offsets = {Vec3{0, 0, 0}, Vec3{0, 1, 0}};
  clip.root_position = {Vec3{0, 0, 0}};
  clip.local_rot = {{mocap::Identity3(), mocap::Identity3()}};
  const std::string path = TempPath("bad_clip.bvh").string();
  std::filesystem::remove(path);
  clip.local_rot[0][1][0] = 2.0;  // not a rotation
  std::string e = ErrorOf([&] { WriteBvh(path, clip); });
  CHECK(e.find("bad_clip.bvh") != std::string::npos);
  CHECK(e.find("not a rotation") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(path));
  clip.local_rot[0][1] = mocap::Identity3();
  clip.names[1] = "two words";
  CHECK(ErrorOf([&] { WriteBvh(path, clip); }).find("blanks") != std::string::npos);
  clip.names[1] = "child";
  clip.parents[1] = 1;
  CHECK_FALSE(ErrorOf([&] { WriteBvh(path, clip); }).empty());
  clip.parents[1] = 0;
  const std::string nowhere = (TempPath("no_such_dir") / "x.bvh").string();
  e = ErrorOf([&] { WriteBvh(nowhere, clip); });
  CHECK(e.find("x.bvh.tmp") != std::string::npos);
  WriteBvh(path, clip);
  CHECK(ReadBvh(path, 0, 1).NumJoints() == 2);
}

TEST_CASE("mocap bvh: errors name the file and line") {
  std::string e = ErrorOf([] { ReadBvh(kDir + "bad_truncated.bvh"); });
  CHECK(e.find("bad_truncated.bvh:195:") != std::string::npos);
  CHECK(e.find("8 of 10 frames") != std::string::npos);
  e = ErrorOf([] { ReadBvh(kDir + "no_such.bvh"); });
  CHECK(e.find("no_such.bvh") != std::string::npos);

  const std::string tiny = kTinyBvh;
  const auto error_with = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = tiny;
    const size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    return ErrorOf([&] { ReadBvh(WriteTemp(name, text), 0, 1); });
  };
  e = error_with("count.bvh", "10 20 30 90 0 0 0 90 0", "10 20 30 90 0 0 0 90");
  CHECK(e.find("count.bvh:20: frame 2 has 8 values, expected 9") != std::string::npos);
  e = error_with("token.bvh", "0 0 0 90 90 0", "0 0 0 90 ninety 0");
  CHECK(e.find("token.bvh:21:") != std::string::npos);
  CHECK(e.find("ninety") != std::string::npos);
  e = error_with("channel.bvh", "Zrotation Xrotation Yrotation", "Zrotation Xrotation Wrotation");
  CHECK(e.find("channel.bvh:9: unknown channel 'Wrotation'") != std::string::npos);
  e = error_with("frames.bvh", "Frames: 4", "Frames: four");
  CHECK(e.find("frames.bvh:17:") != std::string::npos);
  e = error_with("extra.bvh", "Frames: 4", "Frames: 3");
  CHECK(e.find("extra.bvh:22: more frame lines") != std::string::npos);
  e = error_with("offset.bvh", "OFFSET 1 0 0", "OFFSET 1 0");
  CHECK(e.find("offset.bvh:9:") != std::string::npos);
  const std::string cut = tiny.substr(0, tiny.find("\t}\r\n}"));
  e = ErrorOf([&] { ReadBvh(WriteTemp("cut.bvh", cut), 0, 1); });
  CHECK(e.find("cut.bvh:13:") != std::string::npos);
  CHECK(e.find("truncated") != std::string::npos);
}
