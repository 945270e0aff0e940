#include "opapack/recognition/labelling.hpp"

#include <algorithm>
#include <functional>
#include <vector>

#include <fmt/format.h>

#include "opapack/core/error.hpp"
#include "opapack/geometry/hull.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/geometry/validation.hpp"
#include "opapack/properties/properties_io.hpp"
#include "opapack/recognition/name_parser.hpp"

namespace opapack::recognition {
namespace {

// The answer's columns of both label files: the 9 property columns, the materials and the
// confidence (two decimals), without a leading comma.
std::string answer_header() {
  std::string header;
  for (const auto& c : properties::csv_columns()) header += (header.empty() ? "" : ",") + c;
  return header + ",outer_material,inner_material,confidence";
}

std::string answer_cells(const Recognition& recognition) {
  const auto& p = recognition.properties;
  return properties::to_csv_cells(p) + "," + p.outer_material + "," + p.inner_material + "," + fmt::format("{:.2f}", recognition.confidence);
}

}  // namespace

std::optional<ShapeEvidence> shape_evidence(const geometry::TriangleMesh& mesh, const std::string& source) {
  const geometry::MeshReport report = geometry::validate_mesh(mesh, source);
  if (report.open_edges > 0 || report.nonmanifold_edges > 0 || report.inconsistent_edges > 0 || !(report.signed_volume_m3 > 0)) {
    return std::nullopt;
  }
  ShapeEvidence e;
  e.volume_cm3 = report.signed_volume_m3 * 1e6;
  e.area_cm2 = mesh.area() * 1e4;
  e.hull_volume_cm3 = geometry::convex_hull(mesh.vertices, source).volume_m3() * 1e6;
  return e;
}

const std::vector<std::string>& input_columns() {
  static const std::vector<std::string> columns = {"name", "length_cm", "width_cm", "height_cm"};
  return columns;
}

std::vector<std::string> label_columns() {
  std::vector<std::string> columns = {"outer_material", "inner_material"};
  for (const auto& c : properties::csv_columns()) columns.push_back(c);
  return columns;
}

InputRow read_input_row(const CsvRow& row, const std::filesystem::path& mesh_folder, bool with_labels) {
  InputRow input;
  auto& object = input.object;
  const auto size_cm = [&](const char* column) {
    const double cm = row.number(column);
    if (!(cm > 0 && cm <= kMaxSizeCm)) {
      throw_input(row.where(), std::string("column '") + column + "' value '" + row.text(column) + "' is not a size in cm (0 < size <= " +
                                   std::to_string(static_cast<int>(kMaxSizeCm)) + ")");
    }
    return cm;
  };
  object = ObjectDescription(row.required("name"), size_cm("length_cm"), size_cm("width_cm"), size_cm("height_cm"));
  if (!row.text_or("mesh", "").empty()) {
    const std::filesystem::path mesh_path = mesh_folder / row.text("mesh");
    object.shape = shape_evidence(geometry::load_mesh(mesh_path), mesh_path.string());
  }
  if (!row.text_or("mass_kg", "").empty()) {
    const double mass = row.number("mass_kg");
    if (!(mass > 0)) throw_input(row.where(), "column 'mass_kg' value '" + row.text("mass_kg") + "' is not a positive mass");
    object.mass_kg = mass;
  }
  if (with_labels) input.labels = properties::from_csv_row(row, true);
  return input;
}

std::string labels_csv_header(bool explain) { return fmt::format("name,{}{}\n", answer_header(), explain ? ",rationale" : ""); }

std::string labels_csv_row(const std::string& name, const Recognition& recognition, bool explain) {
  std::string line = csv_escape(name);
  line += ',';
  line += answer_cells(recognition);
  if (explain) {
    line += ',';
    line += csv_escape(recognition.rationale);
  }
  line += '\n';
  return line;
}

FolderLabels label_mesh_folder(const std::filesystem::path& folder, const std::string& subset, const Recognizer& recognizer) {
  std::vector<std::filesystem::path> meshes;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.is_regular_file() && geometry::is_mesh_file(entry.path())) meshes.push_back(entry.path());
  }
  std::sort(meshes.begin(), meshes.end());
  if (meshes.empty()) throw_input(folder.string(), "no mesh files (.obj, .stl, .ply, .gltf, .glb) to import");
  FolderLabels labels;
  labels.csv = fmt::format("id,name,category,subset,mesh,{}\n", answer_header());
  for (const auto& mesh_file : meshes) {
    std::string name = mesh_file.stem().string();
    std::replace_if(name.begin(), name.end(), [](char c) { return c == '_' || c == '-'; }, ' ');
    const geometry::TriangleMesh mesh = geometry::load_mesh(mesh_file);
    Eigen::Vector3d extent = mesh.bounds().extents() * 100.0;  // cm, longest first
    std::sort(extent.data(), extent.data() + 3, std::greater<>());
    ObjectDescription object(name, extent[0], extent[1], extent[2]);
    object.shape = shape_evidence(mesh, mesh_file.string());
    const auto r = recognizer.recognize(object);
    const std::string head = parse_name(name).head;
    labels.csv += csv_escape(mesh_file.stem().string()) + "," + csv_escape(name) + "," + csv_escape(head.empty() ? "object" : head) + "," +
                  subset + "," + csv_escape(mesh_file.filename().string());
    labels.csv += ',';
    labels.csv += answer_cells(r);
    labels.csv += '\n';
  }
  labels.meshes = meshes.size();
  return labels;
}

}  // namespace opapack::recognition
