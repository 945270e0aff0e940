// Recognition over files: input rows, the labels CSV, shape evidence and folder labelling.
#include <gtest/gtest.h>

#include "opapack/core/csv.hpp"
#include "opapack/core/error.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/recognition/labelling.hpp"
#include "test_support.hpp"

namespace opapack::recognition {
namespace {

// A closed 10 cm cube, outward faces.
const char* kCubeObj =
    "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nv 0 0 0.1\nv 0.1 0 0.1\nv 0.1 0.1 0.1\nv 0 0.1 0.1\n"
    "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

TEST(Labelling, ShapeEvidenceOfACubeAndNoneForAnOpenSurface) {
  test::TempDir dir;
  test::write_file(dir / "cube.obj", kCubeObj);
  const auto cube = shape_evidence(geometry::load_mesh(dir / "cube.obj"), "cube.obj");
  ASSERT_TRUE(cube.has_value());
  EXPECT_NEAR(cube->volume_cm3, 1000.0, 1e-3);  // float vertices
  EXPECT_NEAR(cube->area_cm2, 600.0, 1e-3);
  EXPECT_NEAR(cube->hull_volume_cm3, 1000.0, 1e-3);  // float vertices
  EXPECT_NEAR(cube->solidity(), 1.0, 1e-9);
  // Without its top, the cube encloses nothing: no evidence rather than a meaningless volume.
  std::string open = kCubeObj;
  open = open.substr(0, open.find("f 5 6 7")) + open.substr(open.find("f 1 2 6"));
  test::write_file(dir / "open.obj", open);
  EXPECT_FALSE(shape_evidence(geometry::load_mesh(dir / "open.obj"), "open.obj").has_value());
}

TEST(Labelling, InputRowsTakeMeshesAndMassesAndNameBadValues) {
  test::TempDir dir;
  test::write_file(dir / "cube.obj", kCubeObj);
  const auto table = CsvTable::parse(
      "name,length_cm,width_cm,height_cm,mesh,mass_kg\nbrick,10,10,10,cube.obj,2\nmug,12,8,10,,\nspoon,18,3,2,,-1\n", "in.csv");
  const auto brick = read_input_row(table.rows()[0], dir.path(), false);
  EXPECT_EQ(brick.object.name, "brick");
  ASSERT_TRUE(brick.object.shape.has_value());
  EXPECT_NEAR(brick.object.shape->volume_cm3, 1000.0, 1e-3);  // float vertices
  EXPECT_EQ(brick.object.mass_kg, 2.0);
  EXPECT_FALSE(brick.labels.has_value());
  const auto mug = read_input_row(table.rows()[1], dir.path(), false);
  EXPECT_FALSE(mug.object.shape.has_value());
  EXPECT_FALSE(mug.object.mass_kg.has_value());
  try {
    read_input_row(table.rows()[2], dir.path(), false);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "in.csv:4: column 'mass_kg' value '-1' is not a positive mass");
  }
  // Scoring needs the label columns.
  EXPECT_THROW(read_input_row(table.rows()[1], dir.path(), true), Error);
}

TEST(Labelling, LabelsCsvHasOneLinePerObjectUnderItsHeader) {
  Recognition r;
  r.properties.sharp = true;
  r.properties.density_level = 5;
  r.properties.outer_material = "steel";
  r.properties.inner_material = "steel";
  r.confidence = 0.876;
  r.rationale = "outer steel (word), sharp (knife)";
  EXPECT_EQ(labels_csv_header(false),
            "name,soft,sharp,fragile,density_level,medicine,edible,household_chemical,ignition,flammable,outer_material,inner_material,"
            "confidence\n");
  EXPECT_EQ(labels_csv_row("knife, chef's", r, false), "\"knife, chef's\",0,1,0,5,0,0,0,0,0,steel,steel,0.88\n");
  EXPECT_EQ(labels_csv_row("knife", r, true), "knife,0,1,0,5,0,0,0,0,0,steel,steel,0.88,\"outer steel (word), sharp (knife)\"\n");
}

// A recogniser that calls everything heavy and sharp, so the test reads the folder logic only.
class SharpEverything final : public Recognizer {
 public:
  Recognition recognize(const ObjectDescription& object) const override {
    Recognition r;
    r.properties.sharp = true;
    r.properties.density_level = object.shape ? 5 : 1;
    r.properties.outer_material = "steel";
    r.properties.inner_material = "steel";
    r.confidence = 0.5;
    return r;
  }
};

TEST(Labelling, AFolderOfMeshesBecomesAPropertyCsvSortedByFileName) {
  test::TempDir dir;
  test::write_file(dir / "steel_block.obj", kCubeObj);
  test::write_file(dir / "a-cube.obj", kCubeObj);
  test::write_file(dir / "notes.txt", "not a mesh");
  const auto labels = label_mesh_folder(dir.path(), "tools", SharpEverything());
  EXPECT_EQ(labels.meshes, 2u);
  const auto table = CsvTable::parse(labels.csv, "labels");
  ASSERT_EQ(table.rows().size(), 2u);
  EXPECT_EQ(table.rows()[0].text("id"), "a-cube");
  EXPECT_EQ(table.rows()[0].text("name"), "a cube");
  EXPECT_EQ(table.rows()[1].text("name"), "steel block");
  EXPECT_EQ(table.rows()[1].text("category"), "block");
  EXPECT_EQ(table.rows()[1].text("subset"), "tools");
  EXPECT_EQ(table.rows()[1].text("mesh"), "steel_block.obj");
  EXPECT_EQ(table.rows()[1].text("density_level"), "5");  // the closed mesh gave shape evidence
  test::TempDir empty;
  EXPECT_THROW(label_mesh_folder(empty.path(), "tools", SharpEverything()), Error);
}

}  // namespace
}  // namespace opapack::recognition
