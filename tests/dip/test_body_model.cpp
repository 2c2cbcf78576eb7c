#include "tests/torch_doctest.h"

#include "dip/body/body_model.h"
#include "dip/body/mannequin_body.h"
#include "dip/body/skeleton.h"
#include "dip/motion/pose_record.h"

using namespace dip;

TEST_CASE("body model: mannequin surface, markers and feet follow the pose") {
  auto body = DefaultBody();
  CHECK(body->MarkerNames().size() == 67);
  CHECK(body->FootContactNames().size() >= 6);
  const auto nv = body->RestVertices().size(0);
  CHECK(nv > 3000);
  CHECK((body->SkinWeights().sum(1) - 1).abs().max().item<float>() < 1e-5f);

  // rest pose translated: every output moves with the translation
  auto pose = torch::zeros({2, kPoseDim});
  pose[1][kTransOffset + 0] = 0.5f;
  auto out = body->Forward(pose, kBodyMarkers | kBodyVertices | kBodyFeet);
  CHECK(out.vertices.sizes() == torch::IntArrayRef({2, nv, 3}));
  CHECK((out.vertices[0] - body->RestVertices()).abs().max().item<float>() < 1e-5f);
  CHECK((out.vertices[1] - out.vertices[0] - torch::tensor({0.5f, 0.f, 0.f})).abs().max().item<float>() < 1e-5f);
  const auto* mb = dynamic_cast<const MannequinBody*>(body.get());
  REQUIRE(mb != nullptr);
  CHECK((out.markers - out.vertices.index_select(1, mb->MarkerVertices())).abs().max().item<float>() < 1e-5f);
  CHECK((out.feet - out.vertices.index_select(1, mb->FootVertices())).abs().max().item<float>() < 1e-5f);
}

TEST_CASE("body model: bending the left knee moves the left shin, not the right leg") {
  auto body = DefaultBody();
  const auto* mb = dynamic_cast<const MannequinBody*>(body.get());
  auto pose = torch::zeros({1, kPoseDim});
  pose[0][3 * kLeftKnee] = 1.2f;  // flex the knee about x
  auto bent = body->Forward(pose, kBodyFeet).feet[0];
  auto rest = body->Forward(torch::zeros({1, kPoseDim}), kBodyFeet).feet[0];
  auto moved = (bent - rest).norm(2, -1);
  const auto names = body->FootContactNames();
  double left = 0, right = 0;
  for (size_t i = 0; i < names.size(); ++i)
    (names[i].rfind("left", 0) == 0 ? left : right) = std::max(names[i].rfind("left", 0) == 0 ? left : right, moved[static_cast<int64_t>(i)].item<double>());
  CHECK(left > 0.2);
  CHECK(right < 1e-5);
  (void)mb;
}

TEST_CASE("body model: gradients flow from markers to the pose") {
  auto body = DefaultBody();
  auto pose = (0.2 * torch::randn({4, kPoseDim})).requires_grad_(true);
  auto out = body->Forward(pose, kBodyMarkers);
  out.markers.select(-1, 2).sum().backward();
  CHECK(pose.grad().abs().sum().item<float>() > 0.0f);
  CHECK(torch::isfinite(pose.grad()).all().item<bool>());
}
