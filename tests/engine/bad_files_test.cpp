// Bad input fails with a clear error naming the file and the reason, never a crash.
#include <doctest/doctest.h>

#include <stdexcept>
#include <string>

#include "engine/scene/scene_loader.h"
#include "scene_fixtures.h"

using enginetest::DataPath;

namespace {

// The error message of loading `name`, or "" if it loaded.
std::string LoadError(const std::string& path) {
  try {
    engine::LoadScene(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

void CheckError(const std::string& name, const std::string& reason) {
  const std::string path = DataPath(name);
  const std::string msg = LoadError(path);
  INFO("message: " << msg);
  CHECK(msg.find(path) != std::string::npos);
  CHECK(msg.find(reason) != std::string::npos);
}

}  // namespace

TEST_CASE("bad files: missing, unknown format, malformed glTF") {
  CheckError("no_such_file.glb", "no such file");
  CheckError("make_fixtures.py", "unknown scene format");
  CheckError("bad_json.gltf", "not a valid glTF file");
  CheckError("truncated.glb", "not a valid glTF file");
  CheckError("bad_index.gltf", "out of range");
}

TEST_CASE("bad files: empty meshes, non-finite vertices, huge and degenerate scenes") {
  CheckError("empty_mesh.gltf", "no triangle meshes");
  CheckError("nan_vertex.gltf", "vertex 1 is not finite");
  CheckError("nan_vertex.ply", "vertex 1 is not finite");
  CheckError("huge.obj", "too large");
  CheckError("degenerate.obj", "no triangles");
}

TEST_CASE("bad files: PLY errors carry the line number") {
  CheckError("bad_number.ply", ":11: 'zero' is not a number");
  CheckError("bad_index.ply", "uses vertex 9 of 3");
}

TEST_CASE("bad scenes built in code are rejected by FinalizeScene") {
  engine::Scene s;
  s.objects.push_back(enginetest::Quad("floor", 1, 0));
  s.objects[0].mesh.triangles.push_back({0, 1, 42});
  CHECK_THROWS_WITH_AS(engine::FinalizeScene(s, "edited scene"),
                       doctest::Contains("uses vertex 42"), std::runtime_error);
  engine::Scene empty;
  CHECK_THROWS_WITH_AS(engine::FinalizeScene(empty, "edited scene"), doctest::Contains("no triangles"),
                       std::runtime_error);
  engine::LoadOptions bad_scale;
  bad_scale.scale = -1;
  CHECK_THROWS_WITH_AS(engine::LoadScene(DataPath("two_groups.obj"), bad_scale), doctest::Contains("scale"),
                       std::runtime_error);
}
