#pragma once
// One pre-norm transformer encoder layer (self-attention + GELU feed-forward), written
// out so that the ControlNet can run a trainable copy and both stay easy to differentiate.
#include <torch/nn/module.h>
#include <torch/nn/modules/dropout.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/normalization.h>
#include <torch/nn/pimpl.h>

namespace dip {

class EncoderLayerImpl : public torch::nn::Module {
 public:
  EncoderLayerImpl(int width, int ff, int heads, double dropout);
  // x [B, N, width] -> [B, N, width]
  torch::Tensor forward(const torch::Tensor& x);

 private:
  torch::Tensor Attention(const torch::Tensor& x);

  int heads_;
  torch::nn::LayerNorm norm1_{nullptr}, norm2_{nullptr};
  torch::nn::Linear qkv_{nullptr}, proj_{nullptr}, ff1_{nullptr}, ff2_{nullptr};
  torch::nn::Dropout drop_{nullptr};
};
TORCH_MODULE(EncoderLayer);

}  // namespace dip
