#include "dip/train/ema.h"

#include <torch/torch.h>

#include <algorithm>
#include <stdexcept>

namespace dip {

Ema::Ema(const std::vector<std::pair<std::string, at::Tensor>>& params, double decay) : decay_(decay) {
  for (const auto& p : params) averages_.emplace_back(p.first, p.second.detach().clone());
}

void Ema::Update(const std::vector<std::pair<std::string, at::Tensor>>& params) {
  torch::NoGradGuard no_grad;
  const double n = static_cast<double>(updates_);
  const double d = std::min(decay_, (1.0 + n) / (10.0 + n));
  for (size_t i = 0; i < averages_.size(); ++i) averages_[i].second.lerp_(params[i].second.detach(), 1.0 - d);
  ++updates_;
}

std::vector<at::Tensor> Ema::SwapInto(const std::vector<std::pair<std::string, at::Tensor>>& params) const {
  torch::NoGradGuard no_grad;
  std::vector<at::Tensor> saved;
  for (size_t i = 0; i < averages_.size(); ++i) {
    saved.push_back(params[i].second.detach().clone());
    params[i].second.copy_(averages_[i].second);
  }
  return saved;
}

void Ema::Restore(const std::vector<std::pair<std::string, at::Tensor>>& params, const std::vector<at::Tensor>& saved) {
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < saved.size(); ++i) params[i].second.copy_(saved[i]);
}

std::map<std::string, at::Tensor> Ema::State() const {
  std::map<std::string, at::Tensor> out;
  for (const auto& a : averages_) out[a.first] = a.second;
  return out;
}

void Ema::LoadState(const std::map<std::string, at::Tensor>& state, int64_t updates) {
  torch::NoGradGuard no_grad;
  for (auto& a : averages_) {
    auto it = state.find(a.first);
    if (it == state.end()) throw std::runtime_error("missing EMA tensor '" + a.first + "'");
    if (it->second.sizes() != a.second.sizes())
      throw std::runtime_error("EMA tensor '" + a.first + "' has the wrong shape");
    a.second.copy_(it->second);
  }
  updates_ = updates;
}

}  // namespace dip
