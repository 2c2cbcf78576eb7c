#include "tests/torch_doctest.h"

#include <filesystem>
#include <fstream>

#include "dip/io/safetensors.h"

using namespace dip;

namespace {
std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("dip_test_" + name)).string();
}
}  // namespace

TEST_CASE("safetensors: write -> read round trip with metadata") {
  const auto path = TempPath("roundtrip.safetensors");
  std::map<std::string, at::Tensor> t = {
      {"a", torch::arange(12, torch::kFloat).view({3, 4})},
      {"b", torch::tensor({1, -2, 3}, torch::kLong)},
      {"c", torch::randn({2, 2, 2}, torch::kDouble)}};
  WriteSafetensors(path, t, {{"version", 3}, {"name", "test"}});
  auto back = ReadSafetensors(path);
  CHECK(back.metadata.at("version") == 3);
  REQUIRE(back.tensors.size() == 3);
  for (const auto& [k, v] : t) CHECK(torch::equal(back.tensors.at(k), v));
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  std::filesystem::remove(path);
}

TEST_CASE("safetensors: missing, truncated and garbage files fail with the path") {
  const auto path = TempPath("bad.safetensors");
  CHECK_THROWS_WITH(ReadSafetensors(path + ".nope"), doctest::Contains("bad.safetensors.nope"));
  WriteSafetensors(path, {{"x", torch::ones({1000})}});
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 100);
  CHECK_THROWS_WITH(ReadSafetensors(path), doctest::Contains("truncated"));
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << "this is not a tensor file at all";
  }
  CHECK_THROWS_WITH(ReadSafetensors(path), doctest::Contains(path.c_str()));
  std::filesystem::remove(path);
}
