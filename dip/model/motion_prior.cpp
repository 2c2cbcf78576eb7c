#include "dip/model/motion_prior.h"

#include <torch/torch.h>

#include <map>
#include <stdexcept>

#include "dip/io/safetensors.h"
#include "dip/model/control_net.h"
#include "dip/model/motion_denoiser.h"
#include "dip/motion/pose_record.h"

namespace dip {

struct MotionPrior::Impl {
  ModelConfig config;
  FeatureNorm norm;
  MotionDenoiser base{nullptr};
  ControlNet control{nullptr};
  nlohmann::json training = nlohmann::json::object();
};

namespace {

void AppendNamed(const torch::nn::Module& m, const std::string& prefix,
                 std::vector<std::pair<std::string, at::Tensor>>* out) {
  for (const auto& p : m.named_parameters()) out->emplace_back(prefix + p.key(), p.value());
}

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

std::string ShapeText(at::IntArrayRef s) {
  std::string t = "[";
  for (size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + std::to_string(s[i]);
  return t + "]";
}

// Checks a tensor read from `path` against the expected shape and copies it in.
void CopyChecked(const std::string& path, const std::string& name, const at::Tensor& src, at::Tensor dst) {
  if (src.scalar_type() != at::kFloat)
    Fail(path, "tensor '" + name + "' is " + std::string(c10::toString(src.scalar_type())) +
                   ", expected float32");
  if (src.sizes() != dst.sizes())
    Fail(path, "tensor '" + name + "' has shape " + ShapeText(src.sizes()) + ", the config needs " +
                   ShapeText(dst.sizes()));
  if (!torch::isfinite(src).all().item<bool>()) Fail(path, "tensor '" + name + "' has NaN or Inf values");
  torch::NoGradGuard no_grad;
  dst.copy_(src);
}

}  // namespace

MotionPrior::MotionPrior(const ModelConfig& config, const FeatureNorm& norm) : impl_(std::make_unique<Impl>()) {
  config.Validate();
  if (!norm.mean.defined() || !norm.std.defined() || norm.mean.numel() != config.feature_dim ||
      norm.std.numel() != config.feature_dim)
    throw std::invalid_argument("MotionPrior: the feature normalisation must have " +
                                std::to_string(config.feature_dim) + " channels");
  impl_->config = config;
  impl_->norm.mean = norm.mean.detach().to(torch::kFloat32).reshape({-1}).clone();
  impl_->norm.std = norm.std.detach().to(torch::kFloat32).reshape({-1}).clone();
  impl_->base = MotionDenoiser(config);
  impl_->base->eval();
}

MotionPrior::MotionPrior(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MotionPrior::~MotionPrior() = default;
MotionPrior::MotionPrior(MotionPrior&&) noexcept = default;
MotionPrior& MotionPrior::operator=(MotionPrior&&) noexcept = default;

const ModelConfig& MotionPrior::Config() const { return impl_->config; }
const FeatureNorm& MotionPrior::Norm() const { return impl_->norm; }
bool MotionPrior::HasControlNet() const { return !impl_->control.is_empty(); }
const nlohmann::json& MotionPrior::TrainingInfo() const { return impl_->training; }
void MotionPrior::SetTrainingInfo(nlohmann::json info) { impl_->training = std::move(info); }

void MotionPrior::AddControlNet() {
  impl_->control = ControlNet(impl_->config);
  impl_->control->InitFromBase(*impl_->base);
  impl_->control->train(impl_->base->is_training());
}

at::Tensor MotionPrior::Predict(const at::Tensor& x_t, const at::Tensor& t, const at::Tensor& action,
                                const JointHints* hints) const {
  auto h0 = impl_->base->Embed(x_t, t, action);
  if (!hints) return impl_->base->Run(h0, nullptr);
  if (!HasControlNet())
    throw std::invalid_argument("MotionPrior: joint hints given but the model has no ControlNet branch");
  auto residuals = impl_->control->forward(h0, hints->positions, hints->mask);
  return impl_->base->Run(h0, &residuals);
}

std::vector<std::pair<std::string, at::Tensor>> MotionPrior::NamedParameters(PriorPart part) const {
  std::vector<std::pair<std::string, at::Tensor>> out;
  if (part != PriorPart::kControlNet) AppendNamed(*impl_->base, "base.", &out);
  if (part != PriorPart::kBase && HasControlNet()) AppendNamed(*impl_->control, "control.", &out);
  return out;
}

int64_t MotionPrior::ParameterCount(PriorPart part) const {
  int64_t n = 0;
  for (const auto& p : NamedParameters(part)) n += p.second.numel();
  return n;
}

void MotionPrior::SetTraining(bool training) {
  impl_->base->train(training);
  if (HasControlNet()) impl_->control->train(training);
}

void MotionPrior::SetRequiresGrad(PriorPart part, bool value) {
  for (auto& p : NamedParameters(part)) p.second.requires_grad_(value);
}

void MotionPrior::Save(const std::string& path) const {
  std::map<std::string, at::Tensor> tensors;
  for (const auto& p : NamedParameters(PriorPart::kAll)) tensors[p.first] = p.second.detach();
  tensors["norm.mean"] = impl_->norm.mean;
  tensors["norm.std"] = impl_->norm.std;
  nlohmann::json meta = {{"format", kPriorFormat},
                         {"version", kPriorFormatVersion},
                         {"config", impl_->config.ToJson()},
                         {"controlnet", HasControlNet()},
                         {"training", impl_->training}};
  WriteSafetensors(path, tensors, meta);
}

MotionPrior MotionPrior::Load(const std::string& path) {
  TensorFile file = ReadSafetensors(path);
  const auto& meta = file.metadata;
  if (!meta.is_object() || meta.value("format", std::string()) != kPriorFormat)
    Fail(path, std::string("not a DIP motion prior (metadata format is not '") + kPriorFormat + "')");
  const int version = meta.value("version", -1);
  if (version != kPriorFormatVersion)
    Fail(path, "weights format version " + std::to_string(version) + ", this build reads version " +
                   std::to_string(kPriorFormatVersion));
  ModelConfig config;
  try {
    config = ModelConfig::FromJson(meta.at("config"));
  } catch (const std::exception& e) {
    Fail(path, std::string("bad model config: ") + e.what());
  }
  if (config.feature_dim != kFeatureDim || config.frames != kClipFrames)
    Fail(path, "model was built for " + std::to_string(config.frames) + " frames x " +
                   std::to_string(config.feature_dim) + " features, this build uses " +
                   std::to_string(kClipFrames) + " x " + std::to_string(kFeatureDim));
  auto& tensors = file.tensors;
  auto take = [&](const std::string& name) {
    auto it = tensors.find(name);
    if (it == tensors.end()) Fail(path, "missing tensor '" + name + "'");
    auto t = it->second;
    tensors.erase(it);
    return t;
  };
  FeatureNorm norm;
  norm.mean = torch::zeros({config.feature_dim});
  norm.std = torch::ones({config.feature_dim});
  CopyChecked(path, "norm.mean", take("norm.mean"), norm.mean);
  CopyChecked(path, "norm.std", take("norm.std"), norm.std);
  if (!(norm.std > 0).all().item<bool>()) Fail(path, "tensor 'norm.std' has non-positive values");

  MotionPrior prior(config, norm);
  if (meta.value("controlnet", false)) prior.AddControlNet();
  for (auto& [name, dst] : prior.NamedParameters(PriorPart::kAll)) CopyChecked(path, name, take(name), dst);
  if (!tensors.empty()) Fail(path, "unexpected tensor '" + tensors.begin()->first + "' (config mismatch?)");
  prior.impl_->training = meta.value("training", nlohmann::json::object());
  prior.SetTraining(false);
  prior.SetRequiresGrad(PriorPart::kAll, false);
  return prior;
}

}  // namespace dip
