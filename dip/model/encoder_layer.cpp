#include "dip/model/encoder_layer.h"

#include <torch/torch.h>

#include <cmath>

namespace dip {

EncoderLayerImpl::EncoderLayerImpl(int width, int ff, int heads, double dropout) : heads_(heads) {
  norm1_ = register_module("norm1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({width})));
  norm2_ = register_module("norm2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({width})));
  qkv_ = register_module("qkv", torch::nn::Linear(width, 3 * width));
  proj_ = register_module("proj", torch::nn::Linear(width, width));
  ff1_ = register_module("ff1", torch::nn::Linear(width, ff));
  ff2_ = register_module("ff2", torch::nn::Linear(ff, width));
  drop_ = register_module("drop", torch::nn::Dropout(dropout));
}

torch::Tensor EncoderLayerImpl::Attention(const torch::Tensor& x) {
  const int64_t b = x.size(0), n = x.size(1), d = x.size(2), dh = d / heads_;
  // [B, N, 3, H, dh] -> 3 x [B, H, N, dh]
  auto qkv = qkv_(x).view({b, n, 3, heads_, dh}).permute({2, 0, 3, 1, 4});
  auto q = qkv[0] * (1.0 / std::sqrt(static_cast<double>(dh)));
  auto weights = torch::softmax(torch::matmul(q, qkv[1].transpose(-2, -1)), -1);
  auto out = torch::matmul(drop_(weights), qkv[2]);  // [B, H, N, dh]
  return proj_(out.transpose(1, 2).reshape({b, n, d}));
}

torch::Tensor EncoderLayerImpl::forward(const torch::Tensor& x) {
  auto h = x + drop_(Attention(norm1_(x)));
  return h + drop_(ff2_(drop_(torch::gelu(ff1_(norm2_(h))))));
}

}  // namespace dip
