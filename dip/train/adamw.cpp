#include "dip/train/adamw.h"

#include <torch/torch.h>

#include <cmath>
#include <stdexcept>

namespace dip {
namespace {

at::Tensor Find(const std::map<std::string, at::Tensor>& state, const std::string& key, const at::Tensor& like) {
  auto it = state.find(key);
  if (it == state.end()) throw std::runtime_error("missing optimizer tensor '" + key + "'");
  if (it->second.sizes() != like.sizes())
    throw std::runtime_error("optimizer tensor '" + key + "' has the wrong shape");
  return it->second.to(like.scalar_type());
}

}  // namespace

AdamW::AdamW(std::vector<std::pair<std::string, at::Tensor>> params, AdamWOptions options)
    : params_(std::move(params)), options_(options) {
  for (const auto& p : params_) {
    m_.push_back(torch::zeros_like(p.second));
    v_.push_back(torch::zeros_like(p.second));
  }
}

void AdamW::ZeroGrad() {
  for (auto& p : params_)
    if (p.second.grad().defined()) p.second.mutable_grad().zero_();
}

double AdamW::GradNorm() const {
  double total = 0.0;
  for (const auto& p : params_)
    if (p.second.grad().defined()) total += p.second.grad().to(torch::kFloat64).square().sum().item<double>();
  return std::sqrt(total);
}

double AdamW::ClipGradNorm(double max_norm) {
  const double norm = GradNorm();
  if (std::isfinite(norm) && norm > max_norm) {
    const double scale = max_norm / (norm + 1e-6);
    for (auto& p : params_)
      if (p.second.grad().defined()) p.second.mutable_grad().mul_(scale);
  }
  return norm;
}

void AdamW::Step(double lr) {
  torch::NoGradGuard no_grad;
  ++step_;
  const double bc1 = 1.0 - std::pow(options_.beta1, static_cast<double>(step_));
  const double bc2 = 1.0 - std::pow(options_.beta2, static_cast<double>(step_));
  for (size_t i = 0; i < params_.size(); ++i) {
    auto& p = params_[i].second;
    if (!p.grad().defined()) continue;
    const auto& g = p.grad();
    if (options_.weight_decay > 0 && p.dim() >= 2) p.mul_(1.0 - lr * options_.weight_decay);
    m_[i].mul_(options_.beta1).add_(g, 1.0 - options_.beta1);
    v_[i].mul_(options_.beta2).addcmul_(g, g, 1.0 - options_.beta2);
    auto denom = (v_[i] / bc2).sqrt_().add_(options_.eps);
    p.addcdiv_(m_[i], denom, -lr / bc1);
  }
}

std::map<std::string, at::Tensor> AdamW::State() const {
  std::map<std::string, at::Tensor> out;
  for (size_t i = 0; i < params_.size(); ++i) {
    out["m." + params_[i].first] = m_[i];
    out["v." + params_[i].first] = v_[i];
  }
  return out;
}

void AdamW::LoadState(const std::map<std::string, at::Tensor>& state, int64_t step) {
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < params_.size(); ++i) {
    m_[i].copy_(Find(state, "m." + params_[i].first, m_[i]));
    v_[i].copy_(Find(state, "v." + params_[i].first, v_[i]));
  }
  step_ = step;
}

}  // namespace dip
