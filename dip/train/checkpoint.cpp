#include "dip/train/checkpoint.h"

#include <torch/torch.h>

#include <stdexcept>

#include "dip/io/safetensors.h"

namespace dip {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& why) {
  throw std::runtime_error(path + ": " + why);
}

// Moves the tensors whose names start with prefix (prefix removed) into out.
std::map<std::string, at::Tensor> TakePrefix(std::map<std::string, at::Tensor>* all, const std::string& prefix) {
  std::map<std::string, at::Tensor> out;
  for (auto it = all->begin(); it != all->end();) {
    if (it->first.rfind(prefix, 0) == 0) {
      out[it->first.substr(prefix.size())] = it->second;
      it = all->erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

}  // namespace

void SaveCheckpoint(const std::string& path, const MotionPrior& prior, const CheckpointData& data) {
  std::map<std::string, at::Tensor> tensors;
  for (const auto& [name, t] : prior.NamedParameters(PriorPart::kAll)) tensors["prior." + name] = t.detach();
  tensors["prior.norm.mean"] = prior.Norm().mean;
  tensors["prior.norm.std"] = prior.Norm().std;
  for (const auto& [name, t] : data.ema) tensors["ema." + name] = t.detach();
  for (const auto& [name, t] : data.optimizer) tensors["opt." + name] = t.detach();
  tensors["rng.train"] = data.train_rng;
  tensors["rng.default"] = data.default_rng;
  nlohmann::json meta = {{"format", kCheckpointFormat},
                         {"version", kCheckpointVersion},
                         {"config", prior.Config().ToJson()},
                         {"controlnet", prior.HasControlNet()},
                         {"training", prior.TrainingInfo()},
                         {"state", data.state}};
  WriteSafetensors(path, tensors, meta);
}

MotionPrior LoadCheckpoint(const std::string& path, CheckpointData* data) {
  TensorFile file = ReadSafetensors(path);
  const auto& meta = file.metadata;
  if (!meta.is_object() || meta.value("format", std::string()) != kCheckpointFormat)
    Fail(path, std::string("not a DIP training checkpoint (format is not '") + kCheckpointFormat + "')");
  if (meta.value("version", -1) != kCheckpointVersion)
    Fail(path, "checkpoint version " + std::to_string(meta.value("version", -1)) + ", this build reads " +
                   std::to_string(kCheckpointVersion));
  ModelConfig config;
  try {
    config = ModelConfig::FromJson(meta.at("config"));
  } catch (const std::exception& e) {
    Fail(path, std::string("bad model config: ") + e.what());
  }
  auto prior_tensors = TakePrefix(&file.tensors, "prior.");
  auto take = [&](const std::string& name) {
    auto it = prior_tensors.find(name);
    if (it == prior_tensors.end()) Fail(path, "missing tensor 'prior." + name + "'");
    return it->second;
  };
  FeatureNorm norm{take("norm.mean"), take("norm.std")};
  if (norm.mean.numel() != config.feature_dim || norm.std.numel() != config.feature_dim)
    Fail(path, "feature normalisation does not match the config");
  MotionPrior prior(config, norm);
  if (meta.value("controlnet", false)) prior.AddControlNet();
  torch::NoGradGuard no_grad;
  for (auto& [name, dst] : prior.NamedParameters(PriorPart::kAll)) {
    auto src = take(name);
    if (src.sizes() != dst.sizes() || src.scalar_type() != dst.scalar_type())
      Fail(path, "tensor 'prior." + name + "' does not match the config");
    dst.copy_(src);
  }
  prior.SetTrainingInfo(meta.value("training", nlohmann::json::object()));
  data->ema = TakePrefix(&file.tensors, "ema.");
  data->optimizer = TakePrefix(&file.tensors, "opt.");
  auto rng = TakePrefix(&file.tensors, "rng.");
  if (!rng.count("train") || !rng.count("default")) Fail(path, "missing random generator state");
  data->train_rng = rng.at("train");
  data->default_rng = rng.at("default");
  data->state = meta.value("state", nlohmann::json::object());
  return prior;
}

}  // namespace dip
