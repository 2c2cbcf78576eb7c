#pragma once
// The base denoiser phi of eq. 2 (MDM style): x0_hat = phi(x_t, t, a). A transformer
// encoder over the frame tokens plus one condition token, MLP(sinusoidal(t)) + action
// embedding; the action embedding has a "null" row for condition dropout. Input and
// output are in the dataset's normalised feature space [B, S, 135].
#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/modules/embedding.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/normalization.h>
#include <torch/nn/pimpl.h>

#include <vector>

#include "dip/model/model_config.h"

namespace dip {

class MotionDenoiserImpl : public torch::nn::Module {
 public:
  explicit MotionDenoiserImpl(const ModelConfig& config);

  // Token sequence h0 [B, 1 + N, d]: the condition token, then the frame tokens with
  // their positions. x_t [B, S, F]; t int64 [B] model timesteps; action int64 [B]
  // (-1 or kNumActions: the null action).
  torch::Tensor Embed(const torch::Tensor& x_t, const torch::Tensor& t, const torch::Tensor& action);
  // Runs the encoder layers on h0; residuals (one [B, 1 + N, d] per layer, from the
  // ControlNet) are added after each layer when given. Returns x0_hat [B, S, F].
  torch::Tensor Run(const torch::Tensor& h0, const std::vector<torch::Tensor>* residuals);
  torch::Tensor forward(const torch::Tensor& x_t, const torch::Tensor& t, const torch::Tensor& action);

  const ModelConfig& config() const { return config_; }
  int NumLayers() const { return config_.layers; }
  // The layer modules, for the ControlNet's trainable copy.
  torch::nn::ModuleList& layers() { return layers_; }

 private:
  ModelConfig config_;
  torch::nn::Linear input_proj_{nullptr}, output_proj_{nullptr};
  torch::nn::Sequential time_mlp_{nullptr};
  torch::nn::Embedding action_embed_{nullptr};
  torch::nn::ModuleList layers_{nullptr};
  torch::nn::LayerNorm final_norm_{nullptr};
  torch::Tensor positions_;  // [1 + N, d] fixed sinusoidal positions (not a parameter)
};
TORCH_MODULE(MotionDenoiser);

// Sinusoidal embedding of positions or timesteps: values [B] -> [B, dim].
torch::Tensor SinusoidalEmbedding(const torch::Tensor& values, int dim);

}  // namespace dip
