#include "opapack/catalog/catalog.hpp"

#include <algorithm>
#include <cstdlib>

#include "opapack/catalog/catalog_io.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/text.hpp"

namespace opapack::catalog {

void Catalog::add(CatalogObject object) {
  check_object_id(object.id, object.source);
  if (by_id_.count(object.id) != 0) throw_input(object.source, "object id '" + object.id + "' appears twice in the catalog");
  // Ids name mesh folders: two that differ only in case would share one on some file systems.
  const std::string folded = ascii_lower(object.id);
  if (const auto it = by_folded_id_.find(folded); it != by_folded_id_.end()) {
    throw_input(object.source, "object id '" + object.id + "' differs only in case from '" + objects_[it->second].id + "'");
  }
  by_folded_id_.emplace(folded, objects_.size());
  by_id_.emplace(object.id, objects_.size());
  objects_.push_back(std::move(object));
}

void Catalog::merge(Catalog other) {
  for (auto& object : other.objects_) add(std::move(object));
}

const CatalogObject* Catalog::find(const std::string& id) const {
  const auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : &objects_[it->second];
}

const CatalogObject& Catalog::at(const std::string& id) const {
  const CatalogObject* object = find(id);
  if (object == nullptr) throw_usage("unknown object id '" + id + "' (see 'opapack catalog list')");
  return *object;
}

std::vector<std::size_t> Catalog::subset_indices(const std::string& subset) const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const std::string& s = objects_[i].subset;
    if (s == subset || (subset == "all" && is_paper_subset(s))) out.push_back(i);
  }
  if (out.empty()) {
    std::string known = "all";
    for (const auto& [name, count] : subset_counts()) known += ", " + name;
    throw_usage("unknown or empty subset '" + subset + "' (known: " + known + ")");
  }
  return out;
}

std::map<std::string, std::size_t> Catalog::subset_counts() const {
  std::map<std::string, std::size_t> counts;
  for (const auto& o : objects_) ++counts[o.subset];
  return counts;
}

std::filesystem::path data_home() {
  if (const char* home = std::getenv("OPAPACK_HOME"); home != nullptr && *home != '\0') return home;
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg != nullptr && *xdg != '\0') return std::filesystem::path(xdg) / "opapack";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return std::filesystem::path(home) / ".local" / "share" / "opapack";
  }
  return std::filesystem::current_path() / ".opapack";
}

void check_import_ids(const Catalog& imported, const std::filesystem::path& destination) {
  const auto refuse_clash = [&](const Catalog& existing, const std::string& name) {
    for (const auto& o : imported.objects()) {
      if (existing.find(o.id) != nullptr) {
        throw_input(o.source, "object id '" + o.id + "' is already taken by " + name + "; give the import other ids");
      }
    }
  };
  refuse_clash(builtin_catalog(), "a built-in object");
  const auto folder = data_home() / "catalogs";
  std::error_code ec;
  if (!std::filesystem::equivalent(std::filesystem::absolute(destination).parent_path(), folder, ec)) return;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.path().extension() != ".json" || std::filesystem::equivalent(entry.path(), destination, ec)) continue;
    refuse_clash(load_catalog_file(entry.path()), "the imported catalog " + entry.path().string());
  }
}

Catalog load_default_catalog(const std::vector<std::filesystem::path>& extra) {
  Catalog catalog = builtin_catalog();
  std::vector<std::filesystem::path> files;
  const auto folder = data_home() / "catalogs";
  std::error_code ec;
  if (std::filesystem::is_directory(folder, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : extra) {
    if (std::find(files.begin(), files.end(), file) == files.end()) files.push_back(file);
  }
  for (const auto& file : files) catalog.merge(load_catalog_file(file));
  return catalog;
}

}  // namespace opapack::catalog
