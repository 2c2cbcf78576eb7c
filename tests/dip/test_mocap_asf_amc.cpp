// ASF/AMC reader: CMU and HDM05 skeletons, units, the Acclaim rotation convention,
// quirks (CRLF, Latin-1, unwrapped angles, missing bones) and error messages.
#include "tests/error_of.h"
#include "tests/temp_files.h"
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "dip/mocap/asf_amc.h"

using namespace dip;
using mocap::Mat3;
using mocap::Vec3;

namespace {

const std::string kDir = std::string(DIP_TEST_DATA) + "/mocap/";
constexpr double kUnit = 0.0254 / 0.45;  // metres per ASF length unit (length 0.45)
constexpr double kDeg = 3.14159265358979323846 / 180.0;

using dip_test::Remember;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("dip_test_mocap_asf_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path, std::ios::binary) << text;
  return Remember(path.string());
}

// Hand-written elementary rotations, independent of mocap_math.
Mat3 Rx(double a) { return {1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)}; }
Mat3 Ry(double a) { return {std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)}; }
Mat3 Rz(double a) { return {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1}; }
Mat3 M(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return c;
}
double MaxDiff(const Mat3& a, const Mat3& b) {
  double d = 0;
  for (int i = 0; i < 9; ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}
double Dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// The first AMC frame of `path` with only a root line: every bone at zero (rest pose).
std::string RestAmc() { return "#!OML:ASF x\n:FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\n"; }

using dip_test::ErrorOf;

}  // namespace

TEST_CASE("mocap asf: CMU 16 skeleton bones, hierarchy order and units") {
  const AsfSkeleton s = ReadAsf(kDir + "16.asf");
  REQUIRE(s.bones.size() == 30);
  const char* expected[] = {"lhipjoint", "lfemur",    "ltibia",    "lfoot",    "ltoes",     "rhipjoint",
                            "rfemur",    "rtibia",    "rfoot",     "rtoes",    "lowerback", "upperback",
                            "thorax",    "lowerneck", "upperneck", "head",     "lclavicle", "lhumerus",
                            "lradius",   "lwrist",    "lhand",     "lfingers", "lthumb",    "rclavicle",
                            "rhumerus",  "rradius",   "rwrist",    "rhand",    "rfingers",  "rthumb"};
  for (int b = 0; b < 30; ++b) CHECK(s.bones[b].name == expected[b]);
  for (int b = 0; b < 30; ++b) CHECK(s.bones[b].parent < b);
  CHECK(s.bones[s.BoneIndex("lfemur")].parent == s.BoneIndex("lhipjoint"));
  CHECK(s.bones[s.BoneIndex("lhipjoint")].parent == -1);
  CHECK(s.bones[s.BoneIndex("lthumb")].parent == s.BoneIndex("lwrist"));
  CHECK(s.metres_per_unit == doctest::Approx(kUnit));
  // lfemur: length 7.03469 units, axis 0 0 20 XYZ, dof rx ry rz.
  const AsfBone& femur = s.bones[s.BoneIndex("lfemur")];
  CHECK(femur.length == doctest::Approx(7.03469 * kUnit).epsilon(1e-12));
  CHECK(femur.length == doctest::Approx(0.3971).epsilon(1e-3));
  CHECK(MaxDiff(femur.axis, Rz(20 * kDeg)) < 1e-12);
  REQUIRE(femur.dofs.size() == 3);
  CHECK(femur.dofs[0] == kAsfRx);
  CHECK(femur.dofs[2] == kAsfRz);
  CHECK(s.bones[s.BoneIndex("lclavicle")].dofs.size() == 2);
  CHECK(s.bones[s.BoneIndex("lhipjoint")].dofs.empty());
  CHECK(s.root_order.size() == 6);
}

TEST_CASE("mocap asf: CMU 16_15 root height, toe below hip, orthonormal rotations") {
  const MocapMotion m = ReadAsfAmc(kDir + "16.asf", kDir + "16_15_first10.amc", 120.0);
  REQUIRE(m.NumFrames() == 10);
  REQUIRE(m.NumJoints() == 31);
  CHECK(m.fps == 120.0);
  CHECK(m.joints[0].name == "root");
  CHECK(m.JointIndex("ltoes") == 5);
  CHECK(m.JointIndex("nope") == -1);
  // 16_15 frame 1: root 1.22935 17.2598 -26.9208 (units) -> standing height ~0.97 m.
  CHECK(m.global_pos[0][0][1] == doctest::Approx(17.2598 * kUnit).epsilon(1e-9));
  CHECK(m.global_pos[0][0][1] == doctest::Approx(0.974).epsilon(2e-3));
  CHECK(m.global_pos[0][0][2] == doctest::Approx(-26.9208 * kUnit).epsilon(1e-9));
  const int lhip = m.JointIndex("lfemur"), ltoe = m.JointIndex("ltoes"), head = m.JointIndex("head");
  for (int f = 0; f < m.NumFrames(); ++f) {
    CHECK(m.global_pos[f][ltoe][1] < m.global_pos[f][lhip][1] - 0.6);
    CHECK(m.global_pos[f][head][1] > m.global_pos[f][0][1] + 0.4);
    for (int j = 0; j < m.NumJoints(); ++j) {
      CHECK(mocap::OrthonormalityError(m.global_rot[f][j]) < 1e-12);
      CHECK(mocap::Determinant(m.global_rot[f][j]) == doctest::Approx(1.0));
    }
  }
  // The foot touches the floor (CMU floor at y = 0) within a few centimetres.
  double lowest = 1e9;
  for (int j = 0; j < m.NumJoints(); ++j) lowest = std::min(lowest, m.BoneEnd(0, j)[1]);
  CHECK(lowest > -0.03);
  CHECK(lowest < 0.06);
}

TEST_CASE("mocap asf: Acclaim convention R = R_parent C M C^-1 and bone ends") {
  const MocapMotion m = ReadAsfAmc(kDir + "16.asf", kDir + "16_15_first10.amc", 120.0);
  // Frame 1 of 16_15: root ... 0.489518 -4.81374 -3.87663; lfemur -28.6707 -0.503906 -17.9786
  // (axis 0 0 20 XYZ, dof rx ry rz): local = Rz(20) [Rz(rz) Ry(ry) Rx(rx)] Rz(-20).
  const Mat3 root = M(Rz(-3.87663 * kDeg), M(Ry(-4.81374 * kDeg), Rx(0.489518 * kDeg)));
  CHECK(MaxDiff(m.global_rot[0][0], root) < 1e-12);
  const int femur = m.JointIndex("lfemur");
  const Mat3 dof = M(Rz(-17.9786 * kDeg), M(Ry(-0.503906 * kDeg), Rx(-28.6707 * kDeg)));
  const Mat3 local = M(Rz(20 * kDeg), M(dof, Rz(-20 * kDeg)));
  CHECK(MaxDiff(m.LocalRotation(0, femur), local) < 1e-12);
  // lhipjoint has no dofs: it moves rigidly with the root.
  CHECK(MaxDiff(m.global_rot[0][m.JointIndex("lhipjoint")], root) < 1e-12);
  // Every child starts where its parent bone ends; the position rule of mocap_motion.h.
  for (int f = 0; f < m.NumFrames(); ++f) {
    for (int j = 1; j < m.NumJoints(); ++j) {
      const int p = m.joints[j].parent;
      const Vec3 expect = mocap::Add(m.global_pos[f][p], mocap::Mul(m.global_rot[f][p], m.joints[j].offset));
      CHECK(Dist(m.global_pos[f][j], expect) < 1e-12);
      if (p > 0) CHECK(Dist(m.global_pos[f][j], m.BoneEnd(f, p)) < 1e-12);
    }
  }
}

TEST_CASE("mocap asf: rest pose (missing bones are zero) is the sum of offsets") {
  const std::string amc = WriteTemp("rest.amc", RestAmc());
  const MocapMotion m = ReadAsfAmc(kDir + "16.asf", amc, 30.0);
  REQUIRE(m.NumFrames() == 1);
  const AsfSkeleton s = ReadAsf(kDir + "16.asf");
  for (int j = 0; j < m.NumJoints(); ++j) {
    CHECK(MaxDiff(m.global_rot[0][j], mocap::Identity3()) < 1e-12);
    Vec3 sum{0, 0, 0};
    for (int k = j; k >= 0; k = m.joints[k].parent) sum = mocap::Add(sum, m.joints[k].offset);
    CHECK(Dist(m.global_pos[0][j], sum) < 1e-12);
  }
  // At rest each bone points along its ASF direction with its ASF length.
  const int femur = m.JointIndex("lfemur");
  const AsfBone& bone = s.bones[s.BoneIndex("lfemur")];
  const Vec3 end = mocap::Add(m.global_pos[0][femur], mocap::Scale(bone.direction, bone.length));
  CHECK(Dist(m.BoneEnd(0, femur), end) < 1e-12);
  CHECK(Dist(m.global_pos[0][m.JointIndex("ltibia")], end) < 1e-12);
  // Left leg on +x, head on top.
  CHECK(m.global_pos[0][m.JointIndex("lfoot")][0] > 0.05);
  CHECK(m.global_pos[0][m.JointIndex("rfoot")][0] < -0.05);
  CHECK(m.BoneEnd(0, m.JointIndex("head"))[1] > 0.6);
}

TEST_CASE("mocap asf: HDM05 CRLF, Latin-1 header, angles beyond 360 degrees, lying down") {
  const AsfSkeleton s = ReadAsf(kDir + "HDM_bd.asf");
  CHECK(s.bones.size() == 30);
  CHECK(s.bones[s.BoneIndex("lfemur")].length == doctest::Approx(7.34031 * kUnit).epsilon(1e-12));
  const MocapMotion first = ReadAmc(s, kDir + "HDM_bd_lieDownFloor_001_first10.amc", 120.0);
  REQUIRE(first.NumFrames() == 10);
  // Frame 1: root 0.291901 17.4012 21.7374 -732.612 -169.755 -719.733 (same as -12.612, .., 0.267).
  const Mat3 wrapped = M(Rz(0.267 * kDeg), M(Ry(-169.755 * kDeg), Rx(-12.612 * kDeg)));
  CHECK(MaxDiff(first.global_rot[0][0], wrapped) < 1e-9);
  CHECK(first.global_pos[0][0][1] == doctest::Approx(17.4012 * kUnit).epsilon(1e-9));
  CHECK(first.global_pos[0][0][1] > 0.9);
  // The last frames lie on the floor: the root is below 15 cm.
  const MocapMotion last = ReadAmc(s, kDir + "HDM_bd_lieDownFloor_001_last10.amc", 120.0);
  REQUIRE(last.NumFrames() == 10);
  CHECK(last.global_pos[9][0][1] < 0.15);
  CHECK(last.global_pos[9][0][1] > 0.0);
}

TEST_CASE("mocap asf: full 16_49 clip, feet reach the floor") {
  const MocapMotion m = ReadAsfAmc(kDir + "16.asf", kDir + "16_49.amc", 120.0);
  CHECK(m.NumFrames() == 127);
  double lowest = 1e9, highest_root = 0, lowest_root = 1e9;
  for (int f = 0; f < m.NumFrames(); ++f) {
    highest_root = std::max(highest_root, m.global_pos[f][0][1]);
    lowest_root = std::min(lowest_root, m.global_pos[f][0][1]);
    for (int j = 0; j < m.NumJoints(); ++j) lowest = std::min(lowest, m.BoneEnd(f, j)[1]);
  }
  CHECK(lowest > -0.05);
  CHECK(lowest < 0.05);
  CHECK(lowest_root > 0.8);
  CHECK(highest_root < 1.1);
  // A run: the root travels more than 2 m in 1.06 s.
  CHECK(Dist(m.global_pos[0][0], m.global_pos[126][0]) > 2.0);
}

TEST_CASE("mocap asf: errors name the file and line") {
  std::string e = ErrorOf([] { ReadAsfAmc(kDir + "16.asf", kDir + "bad_unknown_bone.amc", 120); });
  CHECK(e.find("bad_unknown_bone.amc:60:") != std::string::npos);
  CHECK(e.find("lfemurx") != std::string::npos);
  e = ErrorOf([] { ReadAsfAmc(kDir + "16.asf", kDir + "bad_value_count.amc", 120); });
  CHECK(e.find("bad_value_count.amc:57:") != std::string::npos);
  CHECK(e.find("expects 1 values, found 2") != std::string::npos);
  e = ErrorOf([] { ReadAsfAmc(kDir + "16.asf", kDir + "bad_number.amc", 120); });
  CHECK(e.find("bad_number.amc:14:") != std::string::npos);
  CHECK(e.find("35.6x95") != std::string::npos);
  e = ErrorOf([] { ReadAsf(kDir + "bad_hierarchy.asf"); });
  CHECK(e.find("bad_hierarchy.asf:316:") != std::string::npos);
  CHECK(e.find("ltibiax") != std::string::npos);
  e = ErrorOf([] { ReadAsfAmc(kDir + "missing.asf", kDir + "16_49.amc", 120); });
  CHECK(e.find("missing.asf") != std::string::npos);
  e = ErrorOf([] { ReadAsfAmc(kDir + "16.asf", kDir + "16_49.amc", 0.0); });
  CHECK(e.find("16_49.amc") != std::string::npos);
}

TEST_CASE("mocap asf: malformed AMC and ASF variants") {
  const AsfSkeleton s = ReadAsf(kDir + "16.asf");
  const auto amc_error = [&](const std::string& name, const std::string& text) {
    const std::string path = WriteTemp(name, text);
    return ErrorOf([&] { ReadAmc(s, path, 120); });
  };
  std::string e = amc_error("gap.amc", RestAmc() + "3\nroot 0 0 0 0 0 0\n");
  CHECK(e.find("gap.amc:6:") != std::string::npos);
  e = amc_error("empty_frame.amc", RestAmc() + "2\n");
  CHECK(e.find("empty_frame.amc:6: frame 2 has no data") != std::string::npos);
  e = amc_error("no_frames.amc", "#!OML:ASF x\n:FULLY-SPECIFIED\n:DEGREES\n");
  CHECK(e.find("no_frames.amc:3: no frames") != std::string::npos);
  e = amc_error("twice.amc", RestAmc() + "lfemur 0 0 0\nlfemur 0 0 0\n");
  CHECK(e.find("twice.amc:7:") != std::string::npos);
  e = amc_error("before.amc", "lfemur 0 0 0\n1\n");
  CHECK(e.find("before.amc:1:") != std::string::npos);
  e = amc_error("nan.amc", RestAmc() + "lfemur nan 0 0\n");
  CHECK(e.find("nan.amc:6:") != std::string::npos);

  // :RADIANS overrides the ASF's degrees.
  const MocapMotion rad = ReadAmc(s, WriteTemp("rad.amc", ":RADIANS\n1\nroot 0 0 0 0.5 0 0\n"), 120);
  CHECK(MaxDiff(rad.global_rot[0][0], Rx(0.5)) < 1e-12);

  const std::string asf = [] {
    std::ifstream in(kDir + "16.asf", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  const auto asf_error = [&](const std::string& name, const std::string& text) {
    return ErrorOf([&] { ReadAsf(WriteTemp(name, text)); });
  };
  // Truncated inside the bone data.
  e = asf_error("cut.asf", asf.substr(0, asf.find("name ltibia")));
  CHECK(e.find("cut.asf:") != std::string::npos);
  CHECK(e.find("truncated") != std::string::npos);
  // A length dof is not supported: say so instead of misreading the AMC.
  std::string with_l = asf;
  with_l.replace(with_l.find("dof rx\n"), 7, "dof rx l\n");
  e = asf_error("dof_l.asf", with_l);
  CHECK(e.find("dof_l.asf:42:") != std::string::npos);
  // A bone left out of :hierarchy.
  std::string orphan = asf;
  orphan.replace(orphan.find("    rhand rfingers\n"), 19, "");
  e = asf_error("orphan.asf", orphan);
  CHECK(e.find("'rfingers' is not connected") != std::string::npos);
  std::string bad_axis = asf;
  bad_axis.replace(bad_axis.find("axis 0 0 20  XYZ"), 16, "axis 0 0 20  XYQ");
  e = asf_error("axis.asf", bad_axis);
  CHECK(e.find("axis.asf:30:") != std::string::npos);
}
