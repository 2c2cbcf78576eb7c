#include "engine/scene/object_category.h"

#include <array>
#include <cctype>
#include <stdexcept>
#include <utility>
#include <vector>

namespace engine {
namespace {

constexpr std::array<std::pair<ObjectCategory, std::string_view>, 8> kNames = {{
    {ObjectCategory::kChair, "chair"},
    {ObjectCategory::kArmchair, "armchair"},
    {ObjectCategory::kSofa, "sofa"},
    {ObjectCategory::kBed, "bed"},
    {ObjectCategory::kTable, "table"},
    {ObjectCategory::kFloor, "floor"},
    {ObjectCategory::kWall, "wall"},
    {ObjectCategory::kOther, "other"},
}};

// Lower-case tokens: "KitchenTable_01" -> kitchen, table; "SofaB" -> sofa, b.
std::vector<std::string> Tokens(std::string_view name) {
  std::vector<std::string> tokens;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) tokens.push_back(cur);
    cur.clear();
  };
  for (size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (!std::isalpha(c)) {
      flush();
      continue;
    }
    const bool upper = std::isupper(c);
    const bool prev_lower = i > 0 && std::islower(static_cast<unsigned char>(name[i - 1]));
    if (upper && prev_lower) flush();
    cur.push_back(static_cast<char>(std::tolower(c)));
  }
  flush();
  return tokens;
}

bool Has(const std::vector<std::string>& tokens, std::initializer_list<std::string_view> words) {
  for (const auto& t : tokens)
    for (auto w : words)
      if (t == w) return true;
  return false;
}

}  // namespace

std::string_view CategoryName(ObjectCategory category) {
  for (const auto& [c, n] : kNames)
    if (c == category) return n;
  return "other";
}

ObjectCategory ParseCategory(std::string_view name) {
  for (const auto& [c, n] : kNames)
    if (n == name) return c;
  throw std::runtime_error("unknown object category '" + std::string(name) +
                           "' (expected chair, armchair, sofa, bed, table, floor, wall or other)");
}

ObjectCategory GuessCategory(std::string_view object_name) {
  const auto t = Tokens(object_name);
  // Things that merely contain a furniture word come first ("floor lamp", "bedside table").
  if (Has(t, {"lamp", "light", "curtain", "curtains", "rug", "carpet", "plant", "tv"}))
    return ObjectCategory::kOther;
  if (Has(t, {"armchair", "armchairs", "recliner"})) return ObjectCategory::kArmchair;
  if (Has(t, {"arm"}) && Has(t, {"chair"})) return ObjectCategory::kArmchair;
  if (Has(t, {"sofa", "sofas", "lsofa", "couch", "settee", "sectional", "loveseat"}))
    return ObjectCategory::kSofa;
  if (Has(t, {"bed", "beds", "mattress"})) return ObjectCategory::kBed;
  if (Has(t, {"table", "tables", "desk", "desks"})) return ObjectCategory::kTable;
  if (Has(t, {"chair", "chairs", "stool", "stools", "bench", "seat"}))
    return ObjectCategory::kChair;
  if (Has(t, {"floor", "ground", "plane"})) return ObjectCategory::kFloor;
  if (Has(t, {"wall", "walls", "ceiling", "room", "shell", "door", "window", "baseboard"}))
    return ObjectCategory::kWall;
  return ObjectCategory::kOther;
}

InsideRule DefaultInsideRule(ObjectCategory category) {
  return (category == ObjectCategory::kFloor || category == ObjectCategory::kWall)
             ? InsideRule::kNone
             : InsideRule::kParity;
}

bool IsSittable(ObjectCategory category) {
  return category == ObjectCategory::kChair || category == ObjectCategory::kArmchair ||
         category == ObjectCategory::kSofa || category == ObjectCategory::kBed;
}

bool IsLieable(ObjectCategory category) {
  return category == ObjectCategory::kSofa || category == ObjectCategory::kBed;
}

}  // namespace engine
