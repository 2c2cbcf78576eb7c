// Label table reader: columns by header name, types, paths, and error messages.
#include "tests/error_of.h"
#include "tests/temp_files.h"
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dip/mocap/asf_amc.h"
#include "dip/mocap/bvh.h"
#include "dip/mocap/labels.h"

using namespace dip;

namespace {

const std::string kDir = std::string(DIP_TEST_DATA) + "/mocap/";

using dip_test::Remember;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("dip_test_mocap_labels_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path, std::ios::binary) << text;
  return Remember(path.string());
}

using dip_test::ErrorOf;

}  // namespace

TEST_CASE("mocap labels: rows, types and paths of the staged format") {
  const LabelTable table = ReadLabels(kDir + "labels.tsv");
  REQUIRE(table.rows.size() == 5);
  const MotionLabel& walk = table.rows[0];
  CHECK(walk.file == "16_15_first10.amc");
  CHECK(walk.subject == "16");
  CHECK(walk.trial == "15");
  CHECK(walk.label == "locomotion");
  CHECK(walk.original_description == "walk");
  CHECK(walk.fps == 120.0);
  CHECK(walk.dataset == "CMU");
  CHECK(walk.skeleton == "16.asf");
  CHECK(walk.frames == 10);
  CHECK(walk.duration_s == doctest::Approx(0.08));
  CHECK_FALSE(walk.IsBvh());
  CHECK(table.rows[1].original_description == "run, veer right");
  CHECK(table.rows[2].subject == "bd");
  CHECK(table.rows[2].trial == "001");
  CHECK(table.rows[3].IsBvh());
  CHECK(table.rows[3].fps == 60.0);
  CHECK(table.rows[3].skeleton == "(bvh header)");
  CHECK(table.Resolve(walk.file) == kDir + "16_15_first10.amc");
  CHECK(table.Resolve("/abs/x.amc") == "/abs/x.amc");
  // Every row reads with its own frame rate and has the frame count the table says.
  for (const MotionLabel& row : table.rows) {
    const MocapMotion m = row.IsBvh()
                              ? ReadBvh(table.Resolve(row.file), row.fps)
                              : ReadAsfAmc(table.Resolve(row.skeleton), table.Resolve(row.file), row.fps);
    CHECK(m.NumFrames() == row.frames);
    CHECK(m.fps == row.fps);
  }
}

TEST_CASE("mocap labels: columns are found by name, extras are optional") {
  const LabelTable table = ReadLabels(kDir + "labels_reordered.tsv");
  REQUIRE(table.rows.size() == 2);
  CHECK(table.rows[0].file == "HDM_bd_lieDownFloor_001_first10.amc");
  CHECK(table.rows[0].label == "lie");
  CHECK(table.rows[0].subject == "bd");
  CHECK(table.rows[1].fps == 60.0);
  CHECK(table.rows[1].original_description == "high sit");
  CHECK(table.rows[1].frames == -1);
  CHECK(table.rows[1].skeleton.empty());
}

TEST_CASE("mocap labels: errors name the file and line") {
  std::string e = ErrorOf([] { ReadLabels(kDir + "labels_bad_fps.tsv"); });
  CHECK(e.find("labels_bad_fps.tsv:3:") != std::string::npos);
  CHECK(e.find("sixty") != std::string::npos);
  e = ErrorOf([] { ReadLabels(kDir + "no_labels.tsv"); });
  CHECK(e.find("no_labels.tsv") != std::string::npos);
  e = ErrorOf([] {
    ReadLabels(
        WriteTemp("nofps.tsv", "file\tsubject\ttrial\tlabel\toriginal_description\nx\t1\t2\tsit\td\n"));
  });
  CHECK(e.find("nofps.tsv:1: missing column 'fps'") != std::string::npos);
  e = ErrorOf([] {
    ReadLabels(WriteTemp(
        "fields.tsv",
        "file\tsubject\ttrial\tlabel\toriginal_description\tfps\nx\t1\t2\tsit\td\t30\ny\t1\t2\tsit\t30\n"));
  });
  CHECK(e.find("fields.tsv:3: expected 6 tab-separated fields, found 5") != std::string::npos);
  e = ErrorOf([] { ReadLabels(WriteTemp("empty.tsv", "")); });
  CHECK(e.find("empty.tsv") != std::string::npos);
  e = ErrorOf([] {
    ReadLabels(WriteTemp("zero.tsv",
                         "file\tsubject\ttrial\tlabel\toriginal_description\tfps\nx\t1\t2\tsit\td\t0\n"));
  });
  CHECK(e.find("zero.tsv:2: fps must be positive") != std::string::npos);
}
