#pragma once
// The three action labels of the paper (appendix A.1, table 4).
#include <string>
#include <string_view>

namespace dip {

enum class Action : int { kLocomotion = 0, kSit = 1, kLie = 2 };
constexpr int kNumActions = 3;

std::string_view ActionName(Action a);  // "locomotion", "sit", "lie"
// Parses "locomotion"/"walk"/"sit"/"lie"; throws std::invalid_argument otherwise.
Action ParseAction(std::string_view name);

}  // namespace dip
