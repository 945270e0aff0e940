#include "opapack/catalog/orientation_cache.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string_view>
#include <unordered_map>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/core/parallel.hpp"
#include "opapack/core/version.hpp"

namespace opapack::catalog {
namespace {

constexpr std::string_view kMagic = "opapack-orientations-1\n";

class Hash {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) value_ = (value_ ^ p[i]) * 0x100000001b3ULL;
  }
  template <typename T>
  void pod(const T& v) {
    bytes(&v, sizeof v);
  }
  std::uint64_t value() const { return value_; }

 private:
  std::uint64_t value_ = 0xcbf29ce484222325ULL;  // FNV-1a
};

class Writer {
 public:
  template <typename T>
  void pod(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    data_.append(p, sizeof v);
  }
  void floats(const std::vector<float>& v) { data_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float)); }
  void text(std::string_view s) {
    pod(static_cast<std::uint32_t>(s.size()));
    data_.append(s);
  }
  const std::string& data() const { return data_; }

 private:
  std::string data_;
};

class Reader {
 public:
  explicit Reader(std::string_view data) : data_(data) {}
  template <typename T>
  bool pod(T& v) {
    if (pos_ + sizeof v > data_.size()) return false;
    std::memcpy(&v, data_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return true;
  }
  bool floats(std::vector<float>& v, std::size_t n) {
    if (pos_ + n * sizeof(float) > data_.size()) return false;
    v.resize(n);
    std::memcpy(v.data(), data_.data() + pos_, n * sizeof(float));
    pos_ += n * sizeof(float);
    return true;
  }
  bool text(std::string& s) {
    std::uint32_t n = 0;
    if (!pod(n) || pos_ + n > data_.size()) return false;
    s.assign(data_.substr(pos_, n));
    pos_ += n;
    return true;
  }
  bool done() const { return pos_ == data_.size(); }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
};

void write_orientation(Writer& w, const geometry::Orientation& o) {
  for (int i = 0; i < 9; ++i) w.pod(o.rotation.data()[i]);
  for (int i = 0; i < 3; ++i) w.pod(o.translation[i]);
  w.pod(o.pose);
  w.pod(o.yaw);
  w.pod(o.probability);
  w.pod(o.maps.nx);
  w.pod(o.maps.ny);
  w.pod(o.maps.cell_m);
  w.pod(o.maps.height_m);
  w.floats(o.maps.bottom);
  w.floats(o.maps.top);
}

bool read_orientation(Reader& r, geometry::Orientation& o) {
  for (int i = 0; i < 9; ++i) {
    if (!r.pod(o.rotation.data()[i])) return false;
  }
  for (int i = 0; i < 3; ++i) {
    if (!r.pod(o.translation[i])) return false;
  }
  if (!r.pod(o.pose) || !r.pod(o.yaw) || !r.pod(o.probability) || !r.pod(o.maps.nx) || !r.pod(o.maps.ny) ||
      !r.pod(o.maps.cell_m) || !r.pod(o.maps.height_m)) {
    return false;
  }
  if (o.maps.nx <= 0 || o.maps.ny <= 0 || o.maps.nx > 4096 || o.maps.ny > 4096) return false;
  const auto n = static_cast<std::size_t>(o.maps.nx) * static_cast<std::size_t>(o.maps.ny);
  return r.floats(o.maps.bottom, n) && r.floats(o.maps.top, n);
}

// A damaged file can parse and still hold nonsense: serve a cached entry only when every value
// is one that the rasteriser could have produced for this object at this cell size.
bool plausible(const std::vector<geometry::Orientation>& list, const CatalogObject& object, double cell_m) {
  return !list.empty() && std::all_of(list.begin(), list.end(), [&](const geometry::Orientation& o) {
    const auto map_value = [](float v, float none) { return v == none || (std::isfinite(v) && std::abs(v) <= 100.0f); };
    return o.rotation.allFinite() && o.translation.allFinite() && o.pose >= 0 && static_cast<std::size_t>(o.pose) < object.poses.size() &&
           o.yaw >= 0 && o.yaw < 8 && o.probability >= 0 && o.probability <= 1 + 1e-9 && o.maps.cell_m == cell_m &&
           std::isfinite(o.maps.height_m) && o.maps.height_m >= 0 &&
           std::all_of(o.maps.bottom.begin(), o.maps.bottom.end(), [&](float v) { return map_value(v, geometry::kNoBottom); }) &&
           std::all_of(o.maps.top.begin(), o.maps.top.end(), [&](float v) { return map_value(v, geometry::kNoTop); });
  });
}

std::string build_stamp() { return std::string(version()) + " " + git_commit(); }

std::filesystem::path cache_file(const std::filesystem::path& dir, double cell_m) {
  return dir / ("orientations-" + std::to_string(std::llround(cell_m * 1e6)) + "um.bin");
}

// Entries of a cache file, keyed by fingerprint; empty when the file is missing, damaged, or
// written by another build or for another cell size.
std::unordered_map<std::uint64_t, std::vector<geometry::Orientation>> load(const std::filesystem::path& file, double cell_m) {
  std::unordered_map<std::uint64_t, std::vector<geometry::Orientation>> entries;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return entries;
  std::string data;
  try {
    data = read_text_file(file);
  } catch (const Error&) {
    return entries;  // an unreadable cache is rebuilt
  }
  if (data.compare(0, kMagic.size(), kMagic) != 0) return entries;
  Reader r(std::string_view(data).substr(kMagic.size()));
  std::string stamp;
  double cell = 0;
  std::uint64_t count = 0;
  if (!r.text(stamp) || stamp != build_stamp() || !r.pod(cell) || cell != cell_m || !r.pod(count)) return entries;
  for (std::uint64_t k = 0; k < count; ++k) {
    std::uint64_t fingerprint = 0;
    std::uint32_t n = 0;
    if (!r.pod(fingerprint) || !r.pod(n) || n > 64) return {};
    std::vector<geometry::Orientation> list(n);
    for (auto& o : list) {
      if (!read_orientation(r, o)) return {};
    }
    entries.emplace(fingerprint, std::move(list));
  }
  if (!r.done()) return {};
  return entries;
}

void save(const std::filesystem::path& file, double cell_m,
          const std::unordered_map<std::uint64_t, std::vector<geometry::Orientation>>& entries) {
  Writer w;
  w.text(build_stamp());
  w.pod(cell_m);
  w.pod(static_cast<std::uint64_t>(entries.size()));
  for (const auto& [fingerprint, list] : entries) {
    w.pod(fingerprint);
    w.pod(static_cast<std::uint32_t>(list.size()));
    for (const auto& o : list) write_orientation(w, o);
  }
  try {
    write_text_file_atomic(file, std::string(kMagic) + w.data());
  } catch (const Error&) {
    // The cache only saves time: a run that cannot write it computes the maps again next time.
  }
}

}  // namespace

std::uint64_t orientation_fingerprint(const CatalogObject& object) {
  Hash h;
  h.bytes(object.id.data(), object.id.size());
  for (const auto* mesh : object.solid_surfaces()) {
    h.pod(mesh->vertices.size());
    for (const auto& v : mesh->vertices) h.bytes(v.data(), 3 * sizeof(double));
    for (const auto& f : mesh->faces) h.bytes(f.data(), 3 * sizeof(int));
  }
  for (const auto& p : object.poses) {
    h.bytes(p.rotation.data(), 9 * sizeof(double));
    h.pod(p.probability);
  }
  return h.value();
}

std::vector<std::vector<geometry::Orientation>> orientations_for(const Catalog& catalog,
                                                                 const std::vector<std::size_t>& indices,
                                                                 double cell_m, std::size_t workers,
                                                                 const std::filesystem::path& cache_dir,
                                                                 OrientationCacheStats* stats) {
  const bool use_cache = !cache_dir.empty();
  const auto file = use_cache ? cache_file(cache_dir, cell_m) : std::filesystem::path();
  auto cached = use_cache ? load(file, cell_m) : decltype(load(file, cell_m)){};
  std::vector<std::vector<geometry::Orientation>> out(indices.size());
  std::vector<std::uint64_t> fingerprints(indices.size());
  std::vector<std::size_t> missing;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    fingerprints[k] = orientation_fingerprint(catalog.objects()[indices[k]]);
    const auto it = cached.find(fingerprints[k]);
    if (it != cached.end() && plausible(it->second, catalog.objects()[indices[k]], cell_m)) {
      out[k] = it->second;
    } else {
      missing.push_back(k);
    }
  }
  parallel_for(missing.size(), workers, [&](std::size_t m, std::size_t) {
    const std::size_t k = missing[m];
    out[k] = catalog.objects()[indices[k]].orientations(cell_m);
  });
  if (use_cache && !missing.empty()) {
    for (std::size_t k : missing) cached[fingerprints[k]] = out[k];
    save(file, cell_m, cached);
  }
  if (stats != nullptr) *stats = {indices.size() - missing.size(), missing.size()};
  return out;
}

}  // namespace opapack::catalog
