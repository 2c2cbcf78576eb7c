#pragma once
// Exponential moving average of the trained weights (what gets shipped).
#include <ATen/core/Tensor.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace dip {

// Exponential moving average of parameters: ema <- d ema + (1 - d) p, with the decay
// warmed up as min(decay, (1 + n) / (10 + n)) so early averages are not stuck at init.
class Ema {
 public:
  Ema(const std::vector<std::pair<std::string, at::Tensor>>& params, double decay);
  void Update(const std::vector<std::pair<std::string, at::Tensor>>& params);
  // Copies the averages into the given (same-named) parameters; returns the old values.
  std::vector<at::Tensor> SwapInto(const std::vector<std::pair<std::string, at::Tensor>>& params) const;
  static void Restore(const std::vector<std::pair<std::string, at::Tensor>>& params,
                      const std::vector<at::Tensor>& saved);

  std::map<std::string, at::Tensor> State() const;  // "<name>"
  void LoadState(const std::map<std::string, at::Tensor>& state, int64_t updates);
  int64_t Updates() const { return updates_; }

 private:
  std::vector<std::pair<std::string, at::Tensor>> averages_;
  double decay_;
  int64_t updates_ = 0;
};

}  // namespace dip
