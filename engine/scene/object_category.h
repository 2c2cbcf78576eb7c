#pragma once
// What kind of thing a scene object is, guessed from its name; the user may edit it.
#include <string>
#include <string_view>

namespace engine {

enum class ObjectCategory { kChair, kArmchair, kSofa, kBed, kTable, kFloor, kWall, kOther };

// How the signed distance decides "inside" for an object (see docs/scene.md):
//   kParity  closed-ish furniture: majority vote of ray-crossing parity over directions,
//   kFacing  oriented scans (PLY): majority vote of "the first hit is a back face",
//   kNone    thin surfaces (floor, walls): never inside; the floor is a half-space anyway.
enum class InsideRule { kParity, kFacing, kNone };

// "chair", "armchair", ...
std::string_view CategoryName(ObjectCategory category);
// Inverse of CategoryName; throws std::runtime_error on an unknown name.
ObjectCategory ParseCategory(std::string_view name);
// Guess from an object name such as "armchair_aws_SofaB_01", "KitchenTable" or
// "living_room": tokens split at non-letters and camel-case humps, then keywords.
ObjectCategory GuessCategory(std::string_view object_name);
// kNone for floors and walls, kParity otherwise.
InsideRule DefaultInsideRule(ObjectCategory category);
// True for the categories a person can sit on.
bool IsSittable(ObjectCategory category);
// True for the categories a person can lie on.
bool IsLieable(ObjectCategory category);

}  // namespace engine
