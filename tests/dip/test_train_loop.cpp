// The training loop on synthetic clips: it learns, resumes exactly, stops on NaN keeping
// the last good checkpoint, and trains a ControlNet with the base frozen.
#include "tests/torch_doctest.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dip/io/safetensors.h"
#include "dip/model/motion_prior.h"
#include "dip/train/synthetic_clips.h"
#include "dip/train/trainer.h"

namespace fs = std::filesystem;

namespace {

std::string FreshDir(const std::string& name) {
  auto dir = fs::temp_directory_path() / "dip_test_train" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

dip::TrainOptions TinyOptions(const std::string& dir) {
  dip::TrainOptions o;
  o.model.layers = 2;
  o.model.width = 32;
  o.model.ff = 64;
  o.model.heads = 2;
  o.model.frames_per_token = 2;
  o.model.dropout = 0.1;
  o.batch = 8;
  o.lr = 1e-3;
  o.warmup_steps = 5;
  o.threads = 1;
  o.validate_every = 0;
  o.validation_batches = 2;
  o.max_minutes = 5;
  o.checkpoint_minutes = 100;
  o.out = dir + "/prior.safetensors";
  o.checkpoint = dir + "/prior.ckpt.safetensors";
  o.seed = 11;
  return o;
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("train: the base prior learns on synthetic clips") {
  const auto dir = FreshDir("learns");
  auto train = dip::SyntheticClips(32, 160, 1);
  auto val = dip::SyntheticClips(16, 160, 2);
  auto o = TinyOptions(dir);
  o.max_steps = 1;
  auto first = dip::TrainPrior(o, train, val);
  CHECK(first.val_loss > 0);
  o.max_steps = 120;
  auto later = dip::TrainPrior(o, train, val);  // resumes from the checkpoint
  CHECK(later.steps == 120);
  CHECK(later.val_loss < 0.8 * first.val_loss);
  auto prior = dip::MotionPrior::Load(o.out);
  CHECK(prior.TrainingInfo().at("steps").get<int64_t>() == 120);
  CHECK(prior.TrainingInfo().at("stage").get<std::string>() == "base");
  CHECK(prior.TrainingInfo().at("val_history").size() >= 2);
}

TEST_CASE("train: a resumed run is identical to an uninterrupted one") {
  auto train = dip::SyntheticClips(16, 160, 3);
  dip::ClipSet none;
  const auto a_dir = FreshDir("straight"), b_dir = FreshDir("resumed");
  auto a = TinyOptions(a_dir);
  a.max_steps = 6;
  a.velocity_loss = 0.5;
  a.max_yaw_degrees = 30;
  dip::TrainPrior(a, train, none);
  auto b = TinyOptions(b_dir);
  b.velocity_loss = 0.5;
  b.max_yaw_degrees = 30;
  b.max_steps = 3;
  dip::TrainPrior(b, train, none);
  b.max_steps = 6;
  auto r = dip::TrainPrior(b, train, none);
  CHECK(r.steps == 6);
  auto wa = dip::ReadSafetensors(a.out).tensors, wb = dip::ReadSafetensors(b.out).tensors;
  REQUIRE(wa.size() == wb.size());
  for (const auto& [name, t] : wa) CHECK_MESSAGE(torch::equal(t, wb.at(name)), name);
  auto ca = dip::ReadSafetensors(a.checkpoint).tensors, cb = dip::ReadSafetensors(b.checkpoint).tensors;
  for (const auto& [name, t] : ca) CHECK_MESSAGE(torch::equal(t, cb.at(name)), name);
}

TEST_CASE("train: a NaN loss stops cleanly and keeps the last good checkpoint") {
  const auto dir = FreshDir("nan");
  auto train = dip::SyntheticClips(8, 160, 4);
  dip::ClipSet none;
  auto o = TinyOptions(dir);
  o.max_steps = 2;
  dip::TrainPrior(o, train, none);
  const auto good_ckpt = Bytes(o.checkpoint), good_out = Bytes(o.out);
  auto bad = train;
  bad.poses = train.poses.clone();
  bad.poses.select(2, 66).fill_(NAN);
  o.max_steps = 10;
  auto r = dip::TrainPrior(o, bad, none);
  CHECK(r.nan_stop);
  CHECK(r.steps == 2);
  CHECK(r.stop_reason.find("non-finite") != std::string::npos);
  CHECK(Bytes(o.checkpoint) == good_ckpt);
  CHECK(Bytes(o.out) == good_out);
}

TEST_CASE("train: the ControlNet trains with the base frozen") {
  const auto dir = FreshDir("controlnet");
  auto train = dip::SyntheticClips(16, 160, 5);
  dip::ClipSet none;
  auto o = TinyOptions(dir);
  o.max_steps = 3;
  dip::TrainPrior(o, train, none);
  auto base = dip::MotionPrior::Load(o.out);

  auto c = TinyOptions(dir);
  c.controlnet = true;
  c.base_model = o.out;
  c.out = dir + "/prior_cn.safetensors";
  c.checkpoint = dir + "/prior_cn.ckpt.safetensors";
  c.max_steps = 4;
  auto r = dip::TrainPrior(c, train, none);
  CHECK(r.steps == 4);
  auto controlled = dip::MotionPrior::Load(c.out);
  REQUIRE(controlled.HasControlNet());
  auto base_params = base.NamedParameters(dip::PriorPart::kBase);
  auto after = controlled.NamedParameters(dip::PriorPart::kBase);
  REQUIRE(base_params.size() == after.size());
  for (size_t i = 0; i < after.size(); ++i) CHECK(torch::equal(base_params[i].second, after[i].second));
  double link_norm = 0;
  for (const auto& [name, p] : controlled.NamedParameters(dip::PriorPart::kControlNet))
    if (name.find("links") != std::string::npos) link_norm += p.abs().sum().item<double>();
  CHECK(link_norm > 0);  // the zero-initialised links have moved
  CHECK(controlled.TrainingInfo().at("stage").get<std::string>() == "controlnet");
  CHECK(controlled.TrainingInfo().at("base").at("steps").get<int64_t>() == 3);

  // A base checkpoint is not resumed as a ControlNet run, and a bad base is named.
  auto wrong = c;
  wrong.checkpoint = o.checkpoint;
  CHECK_THROWS_WITH_AS(dip::TrainPrior(wrong, train, none), doctest::Contains("stage"), std::runtime_error);
  auto missing = c;
  missing.checkpoint = dir + "/none.ckpt";
  missing.base_model = dir + "/no_such_base.safetensors";
  CHECK_THROWS_WITH_AS(dip::TrainPrior(missing, train, none), doctest::Contains("no_such_base"), std::runtime_error);
}
