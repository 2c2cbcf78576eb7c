#include "tests/torch_doctest.h"

#include <cmath>

#include "dip/math/rotations.h"

using namespace dip;

namespace {

at::Tensor RandomAxisAngle(int64_t n, double max_angle, int seed) {
  torch::manual_seed(seed);
  auto axis = torch::randn({n, 3}, torch::kDouble);
  axis = axis / axis.norm(2, -1, true);
  auto angle = torch::rand({n, 1}, torch::kDouble) * max_angle;
  return axis * angle;
}

double MaxAbs(const at::Tensor& t) { return t.abs().max().item<double>(); }

}  // namespace

TEST_CASE("rotations: axis-angle -> matrix is orthonormal with det 1") {
  auto aa = RandomAxisAngle(200, M_PI, 1);
  auto r = AxisAngleToMatrix(aa);
  auto eye = torch::eye(3, torch::kDouble).expand_as(r);
  CHECK(MaxAbs(torch::matmul(r, r.transpose(-1, -2)) - eye) < 1e-12);
  CHECK(MaxAbs(torch::det(r) - 1.0) < 1e-12);
}

TEST_CASE("rotations: round trips axis-angle <-> matrix <-> quaternion <-> 6D") {
  auto aa = RandomAxisAngle(500, M_PI - 1e-3, 2);
  auto r = AxisAngleToMatrix(aa);
  CHECK(MaxAbs(MatrixToAxisAngle(r) - aa) < 1e-9);
  auto q = AxisAngleToQuaternion(aa);
  CHECK(MaxAbs(QuaternionToMatrix(q) - r) < 1e-12);
  CHECK(MaxAbs(QuaternionToAxisAngle(q) - aa) < 1e-9);
  CHECK(MaxAbs(MatrixToQuaternion(r) - q) < 1e-9);
  CHECK(MaxAbs(SixdToMatrix(MatrixTo6d(r)) - r) < 1e-12);
}

TEST_CASE("rotations: known values") {
  auto aa = torch::tensor({{0.0, 0.0, M_PI / 2}}, torch::kDouble);
  auto r = AxisAngleToMatrix(aa)[0];
  // +90 degrees about z takes x to y
  auto x = torch::tensor({1.0, 0.0, 0.0}, torch::kDouble);
  CHECK(MaxAbs(torch::matmul(r, x) - torch::tensor({0.0, 1.0, 0.0}, torch::kDouble)) < 1e-12);
  auto yaw = YawMatrix(torch::tensor(M_PI / 2, torch::kDouble));
  CHECK(MaxAbs(yaw - r) < 1e-12);
}

TEST_CASE("rotations: near zero and near pi") {
  auto tiny = torch::tensor({{1e-9, -2e-9, 3e-10}, {0.0, 0.0, 0.0}}, torch::kDouble);
  CHECK(MaxAbs(MatrixToAxisAngle(AxisAngleToMatrix(tiny)) - tiny) < 1e-15);
  // exactly pi and just below, about several axes
  auto axes = torch::tensor({{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, {0.6, 0.0, 0.8}},
                            torch::kDouble);
  for (double angle : {M_PI, M_PI - 1e-6}) {
    auto aa = axes * angle;
    auto back = MatrixToAxisAngle(AxisAngleToMatrix(aa));
    // at exactly pi, aa and -aa are the same rotation
    auto same = torch::minimum((back - aa).abs().amax(-1), (back + aa).abs().amax(-1));
    CHECK(same.max().item<double>() < 1e-6);
    CHECK(MaxAbs(AxisAngleToMatrix(back) - AxisAngleToMatrix(aa)) < 1e-9);
  }
}

TEST_CASE("rotations: gradients are finite at zero") {
  auto aa = torch::zeros({4, 3}, torch::dtype(torch::kDouble).requires_grad(true));
  auto r = AxisAngleToMatrix(aa);
  auto back = MatrixToAxisAngle(r);
  (r.sum() + back.sum()).backward();
  CHECK(torch::isfinite(aa.grad()).all().item<bool>());
  auto d6 = torch::randn({3, 6}, torch::dtype(torch::kDouble).requires_grad(true));
  SixdToMatrix(d6).sum().backward();
  CHECK(torch::isfinite(d6.grad()).all().item<bool>());
}

TEST_CASE("rotations: gradient of axis-angle -> matrix matches finite differences") {
  auto aa = RandomAxisAngle(3, 2.5, 3).requires_grad_(true);
  auto w = torch::randn({3, 3, 3}, torch::kDouble);
  (AxisAngleToMatrix(aa) * w).sum().backward();
  auto g = aa.grad().clone();
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a) {
      auto p = aa.detach().clone(), m = aa.detach().clone();
      p[i][a] += h;
      m[i][a] -= h;
      double fd = ((AxisAngleToMatrix(p) * w).sum().item<double>() -
                   (AxisAngleToMatrix(m) * w).sum().item<double>()) / (2 * h);
      CHECK(std::abs(fd - g[i][a].item<double>()) < 1e-6);
    }
}

TEST_CASE("rotations: power blending (eq. 16)") {
  auto r0 = AxisAngleToMatrix(RandomAxisAngle(50, M_PI, 4));
  auto r1 = AxisAngleToMatrix(RandomAxisAngle(50, M_PI, 5));
  auto g0 = torch::zeros({50}, torch::kDouble), g1 = torch::ones({50}, torch::kDouble);
  SUBCASE("gamma 0 and 1 return the inputs") {
    CHECK(MaxAbs(RotationPowerBlend(r0, r1, g0) - r0) < 1e-9);
    CHECK(MaxAbs(RotationPowerBlend(r0, r1, g1) - r1) < 1e-6);
  }
  SUBCASE("continuous in gamma and on the geodesic") {
    double prev_angle = 0;
    auto prev = r0;
    for (int k = 1; k <= 20; ++k) {
      auto g = torch::full({50}, k / 20.0, torch::kDouble);
      auto b = RotationPowerBlend(r0, r1, g);
      auto step = MatrixToAxisAngle(torch::matmul(b, prev.transpose(-1, -2))).norm(2, -1);
      auto total = MatrixToAxisAngle(torch::matmul(r1, r0.transpose(-1, -2))).norm(2, -1);
      // each step moves 1/20 of the geodesic distance
      CHECK(MaxAbs(step - total / 20.0) < 1e-6);
      prev = b;
      prev_angle = k;
    }
    CHECK(prev_angle == 20);
  }
  SUBCASE("half way between identity and a 180-degree turn about z") {
    auto eye = torch::eye(3, torch::kDouble).unsqueeze(0);
    auto turn = YawMatrix(torch::tensor({M_PI - 1e-7}, torch::kDouble));
    auto half = RotationPowerBlend(eye, turn, torch::tensor({0.5}, torch::kDouble));
    auto expected = YawMatrix(torch::tensor({(M_PI - 1e-7) / 2}, torch::kDouble));
    CHECK(MaxAbs(half - expected) < 1e-6);
  }
}
