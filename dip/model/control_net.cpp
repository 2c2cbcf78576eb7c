#include "dip/model/control_net.h"

#include <torch/torch.h>

#include <stdexcept>

#include "dip/body/skeleton.h"
#include "dip/model/encoder_layer.h"
#include "dip/model/motion_denoiser.h"

namespace dip {
namespace {

torch::nn::Linear ZeroLinear(int in, int out) {
  torch::nn::Linear l(in, out);
  torch::NoGradGuard no_grad;
  l->weight.zero_();
  l->bias.zero_();
  return l;
}

}  // namespace

ControlNetImpl::ControlNetImpl(const ModelConfig& config) : config_(config) {
  config_.Validate();
  const int d = config_.width;
  const int hint_in = (kNumJoints * 3 + kNumJoints) * config_.frames_per_token;
  hint_encoder_ = register_module(
      "hint_encoder",
      torch::nn::Sequential(torch::nn::Linear(hint_in, d), torch::nn::SiLU(), torch::nn::Linear(d, d),
                            torch::nn::SiLU(), torch::nn::Linear(d, d), torch::nn::SiLU(),
                            ZeroLinear(d, d)));
  layers_ = register_module("layers", torch::nn::ModuleList());
  links_ = register_module("links", torch::nn::ModuleList());
  for (int i = 0; i < config_.layers; ++i) {
    layers_->push_back(EncoderLayer(d, config_.ff, config_.heads, config_.dropout));
    links_->push_back(ZeroLinear(d, d));
  }
}

void ControlNetImpl::InitFromBase(MotionDenoiserImpl& base) {
  torch::NoGradGuard no_grad;
  for (int i = 0; i < config_.layers; ++i) {
    auto src = base.layers()[i]->named_parameters();
    for (auto& p : layers_[i]->named_parameters()) p.value().copy_(src[p.key()]);
  }
}

std::vector<torch::Tensor> ControlNetImpl::forward(const torch::Tensor& h0, const torch::Tensor& positions,
                                                   const torch::Tensor& mask) {
  const int64_t b = h0.size(0), s = config_.frames, n = config_.Tokens();
  if (positions.dim() != 4 || positions.size(0) != b || positions.size(1) != s ||
      positions.size(2) != kNumJoints || positions.size(3) != 3)
    throw std::invalid_argument("ControlNet: hint positions must be [B, S, 22, 3]");
  if (mask.dim() != 3 || mask.size(0) != b || mask.size(1) != s || mask.size(2) != kNumJoints)
    throw std::invalid_argument("ControlNet: hint mask must be [B, S, 22]");
  auto m = mask.to(h0.dtype());
  auto hint = torch::cat({(positions.to(h0.dtype()) * m.unsqueeze(-1)).reshape({b, s, -1}), m}, -1);
  auto emb = hint_encoder_->forward(hint.reshape({b, n, -1}));  // [B, N, d]
  // Only hinted tokens receive the hint embedding.
  auto hinted = (m.reshape({b, n, -1}).amax(-1, true) > 0).to(h0.dtype());
  auto c = h0 + torch::cat({torch::zeros({b, 1, h0.size(2)}, h0.options()), emb * hinted}, 1);
  std::vector<torch::Tensor> residuals;
  residuals.reserve(config_.layers);
  for (int i = 0; i < config_.layers; ++i) {
    c = layers_[i]->as<EncoderLayer>()->forward(c);
    residuals.push_back(links_[i]->as<torch::nn::Linear>()->forward(c));
  }
  return residuals;
}

}  // namespace dip
