#pragma once
/// @file
/// Recognition over files, for the CLI and later the service: the rows of an input CSV as object
/// descriptions, the labels CSV, what a mesh says about its object, and a folder of meshes
/// labelled for `catalog import --dir`.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "opapack/core/csv.hpp"
#include "opapack/geometry/mesh.hpp"
#include "opapack/recognition/recognizer.hpp"

namespace opapack::recognition {

/// What a mesh (metres, any frame) says about its object: volume, area and hull volume in cm
/// units. Nothing for a surface that does not enclose a volume (open, non-manifold or inside
/// out), whose volume would mean nothing.
/// @throws Error(kInput) naming `source` when the mesh is broken (geometry::validate_mesh).
std::optional<ShapeEvidence> shape_evidence(const geometry::TriangleMesh& mesh, const std::string& source);

/// One row of a recognition input CSV.
struct InputRow {
  ObjectDescription object;
  std::optional<properties::Properties> labels;  ///< when asked for: the row's label columns
};

/// The columns an input CSV must have: name, length_cm, width_cm, height_cm.
const std::vector<std::string>& input_columns();
/// The label columns a scored input must have: outer_material, inner_material and the 9
/// property columns.
std::vector<std::string> label_columns();

/// The largest size an input row may give (cm): anything larger is a typo, not a packed object.
inline constexpr double kMaxSizeCm = 500.0;

/// Reads one input row: name and sizes (cm, each in (0, kMaxSizeCm]); optionally `mesh`, a file relative to `mesh_folder`
/// whose shape evidence is taken, and `mass_kg` (> 0). With `with_labels`, the row's labels too.
/// @throws Error(kInput) naming the file, line, column and value at fault, or a mesh that
///         cannot be read.
InputRow read_input_row(const CsvRow& row, const std::filesystem::path& mesh_folder, bool with_labels);

/// The labels CSV: a header line (name, the 9 property columns, outer_material, inner_material,
/// confidence and, with `explain`, rationale), then one line per object, confidence with two
/// decimals. Both end in a newline.
std::string labels_csv_header(bool explain);
std::string labels_csv_row(const std::string& name, const Recognition& recognition, bool explain);

/// A property CSV for a folder of meshes, as catalog::import_folder reads it: one row per mesh
/// file (sorted by file name) with id (the file stem), name (the stem with '_' and '-' as
/// spaces), category (the name's parsed head, or "object"), `subset`, mesh (the file name), the
/// 9 property columns, the materials and the recogniser's confidence. Each object is labelled
/// from its name, its size (the mesh's extents, longest first) and its shape evidence.
struct FolderLabels {
  std::string csv;
  std::size_t meshes = 0;
};
/// @throws Error(kInput) naming the folder when it holds no mesh file, or a mesh that cannot be
///         read.
FolderLabels label_mesh_folder(const std::filesystem::path& folder, const std::string& subset, const Recognizer& recognizer);

}  // namespace opapack::recognition
