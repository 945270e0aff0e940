#include "opapack/catalog/catalog.hpp"
#include "opapack/catalog/generator.hpp"

namespace opapack::catalog {

Catalog builtin_catalog() {
  Catalog catalog;
  for (auto& object : generate_objects()) catalog.add(std::move(object));
  return catalog;
}

}  // namespace opapack::catalog
