#include "dip/model/motion_denoiser.h"

#include <torch/torch.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "dip/model/encoder_layer.h"
#include "dip/motion/action.h"

namespace dip {

torch::Tensor SinusoidalEmbedding(const torch::Tensor& values, int dim) {
  const int half = dim / 2;
  auto freqs = torch::exp(torch::arange(half, torch::kFloat32) * (-std::log(10000.0) / half));
  auto args = values.to(torch::kFloat32).unsqueeze(-1) * freqs.unsqueeze(0);
  auto emb = torch::cat({torch::cos(args), torch::sin(args)}, -1);
  if (dim % 2) emb = torch::cat({emb, torch::zeros({emb.size(0), 1})}, -1);
  return emb;
}

MotionDenoiserImpl::MotionDenoiserImpl(const ModelConfig& config) : config_(config) {
  config_.Validate();
  const int d = config_.width;
  const int token_in = config_.feature_dim * config_.frames_per_token;
  input_proj_ = register_module("input_proj", torch::nn::Linear(token_in, d));
  output_proj_ = register_module("output_proj", torch::nn::Linear(d, token_in));
  time_mlp_ = register_module("time_mlp", torch::nn::Sequential(torch::nn::Linear(d, d), torch::nn::SiLU(),
                                                                torch::nn::Linear(d, d)));
  action_embed_ = register_module("action_embed", torch::nn::Embedding(kNumActions + 1, d));
  layers_ = register_module("layers", torch::nn::ModuleList());
  for (int i = 0; i < config_.layers; ++i)
    layers_->push_back(EncoderLayer(d, config_.ff, config_.heads, config_.dropout));
  final_norm_ = register_module("final_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d})));
  positions_ = SinusoidalEmbedding(torch::arange(config_.Tokens() + 1), d);
}

torch::Tensor MotionDenoiserImpl::Embed(const torch::Tensor& x_t, const torch::Tensor& t,
                                        const torch::Tensor& action) {
  const int64_t b = x_t.size(0);
  if (x_t.dim() != 3 || x_t.size(1) != config_.frames || x_t.size(2) != config_.feature_dim)
    throw std::invalid_argument("MotionDenoiser: x_t must be [B, " + std::to_string(config_.frames) +
                                ", " + std::to_string(config_.feature_dim) + "]");
  if (t.numel() != b || action.numel() != b)
    throw std::invalid_argument("MotionDenoiser: t and action need one entry per batch row");
  // The null action (condition dropout) is the last embedding row.
  auto a = action.to(torch::kLong).reshape({b});
  a = torch::where(a < 0, torch::full_like(a, kNumActions), a).clamp(0, kNumActions);
  auto cond = time_mlp_->forward(SinusoidalEmbedding(t.reshape({b}), config_.width)) +
              action_embed_(a);                                   // [B, d]
  auto tokens = x_t.reshape({b, config_.Tokens(), -1});            // frames_per_token frames a token
  auto h = torch::cat({cond.unsqueeze(1), input_proj_(tokens)}, 1);  // [B, 1 + N, d]
  return h + positions_.to(h.dtype()).unsqueeze(0);
}

torch::Tensor MotionDenoiserImpl::Run(const torch::Tensor& h0, const std::vector<torch::Tensor>* residuals) {
  if (residuals && static_cast<int>(residuals->size()) != config_.layers)
    throw std::invalid_argument("MotionDenoiser: one ControlNet residual per layer expected");
  auto h = h0;
  for (int i = 0; i < config_.layers; ++i) {
    h = layers_[i]->as<EncoderLayer>()->forward(h);
    if (residuals) h = h + (*residuals)[i];  // eq. 4: zero-initialised ControlNet links
  }
  auto out = output_proj_(final_norm_(h).slice(1, 1));  // drop the condition token
  return out.reshape({h0.size(0), config_.frames, config_.feature_dim});
}

torch::Tensor MotionDenoiserImpl::forward(const torch::Tensor& x_t, const torch::Tensor& t,
                                          const torch::Tensor& action) {
  return Run(Embed(x_t, t, action), nullptr);
}

}  // namespace dip
