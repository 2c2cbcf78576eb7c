#include "dip/motion/action.h"

#include <stdexcept>

namespace dip {

std::string_view ActionName(Action a) {
  switch (a) {
    case Action::kLocomotion: return "locomotion";
    case Action::kSit: return "sit";
    case Action::kLie: return "lie";
  }
  return "unknown";
}

Action ParseAction(std::string_view name) {
  if (name == "locomotion" || name == "walk") return Action::kLocomotion;
  if (name == "sit") return Action::kSit;
  if (name == "lie") return Action::kLie;
  throw std::invalid_argument("unknown action '" + std::string(name) +
                              "' (expected locomotion, sit or lie)");
}

}  // namespace dip
