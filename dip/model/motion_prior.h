#pragma once
// The motion prior: the base denoiser phi (eq. 2), the optional ControlNet branch
// (eq. 4), the dataset's feature normalisation and the model config, saved together in
// one safetensors file (independent of the LibTorch version). Torch modules stay inside
// the .cpp files; this header passes at::Tensor only.
#include <ATen/core/Tensor.h>

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "dip/model/model_config.h"
#include "dip/motion/features.h"

namespace dip {

// Keyframe joint hints J for the ControlNet, in the canonical clip frame (metres).
struct JointHints {
  at::Tensor positions;  // [B, S, 22, 3]; ignored where mask is 0
  at::Tensor mask;       // [B, S, 22], 1 where the joint is hinted at that frame
};

enum class PriorPart { kBase, kControlNet, kAll };

constexpr const char* kPriorFormat = "dip-motion-prior";
constexpr int kPriorFormatVersion = 1;

class MotionPrior {
 public:
  // A randomly initialised prior (seed torch first for a reproducible initialisation).
  MotionPrior(const ModelConfig& config, const FeatureNorm& norm);
  ~MotionPrior();
  MotionPrior(MotionPrior&&) noexcept;
  MotionPrior& operator=(MotionPrior&&) noexcept;

  // Throws std::runtime_error naming the file for a missing, truncated or mismatched
  // file (wrong format or version, missing or misshapen tensors, non-finite values).
  // The loaded prior is in evaluation mode with frozen parameters.
  static MotionPrior Load(const std::string& path);
  // Writes the weights, config, normalisation and training info (atomically).
  void Save(const std::string& path) const;

  // x0_hat = phi(x_t, t, a) (eq. 2) or varphi(x_t, t, a, J) (eq. 4) when hints are given.
  // x_t [B, S, 135] normalised features; t int64 [B] model timesteps in [0, T);
  // action int64 [B] (static_cast<int>(Action), or -1 for unconditioned). Gradients flow
  // to x_t (and to the parameters that require them). Throws std::invalid_argument for
  // bad shapes or hints without a ControlNet.
  at::Tensor Predict(const at::Tensor& x_t, const at::Tensor& t, const at::Tensor& action,
                     const JointHints* hints = nullptr) const;

  const ModelConfig& Config() const;
  const FeatureNorm& Norm() const;
  bool HasControlNet() const;
  // Adds a fresh ControlNet branch: a copy of the base layers and zero-initialised links,
  // so the prior predicts exactly what the base does until the branch is trained.
  void AddControlNet();

  // Live parameter tensors (writing into them under NoGradGuard changes the model), named
  // as in the weights file ("base.*", "control.*").
  std::vector<std::pair<std::string, at::Tensor>> NamedParameters(PriorPart part) const;
  int64_t ParameterCount(PriorPart part) const;
  void SetTraining(bool training);                 // dropout on or off
  void SetRequiresGrad(PriorPart part, bool value);  // freeze or unfreeze

  // Free-form training summary stored in the file (steps, minutes, losses, ...).
  const nlohmann::json& TrainingInfo() const;
  void SetTrainingInfo(nlohmann::json info);

 private:
  struct Impl;
  explicit MotionPrior(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace dip
