#pragma once
// A small scene for the viz tests: a knife (sharp) with a towel (soft) on it and a second knife
// 2 cm away, in a 10 cm box, packed without physics.
#include <memory>

#include "opapack/packing/runner.hpp"
#include "test_support.hpp"

namespace opapack::viz {

struct KnifeAndTowel {
  catalog::Catalog catalog;
  std::unique_ptr<packing::PackingModel> model;
  std::unique_ptr<packing::EpisodeResult> episode_;
  const packing::EpisodeResult& episode() const { return *episode_; }
  KnifeAndTowel() {
    catalog.add(test::box_object("knife", {0.04, 0.04, 0.02}, test::with_flags({properties::Flag::kSharp})));
    // Its name tries to end the viewer page's script element (ids may not hold such characters).
    auto towel = test::box_object("towel", {0.04, 0.04, 0.01}, test::with_flags({properties::Flag::kSoft}));
    towel.name = "towel </script> cloth";
    catalog.add(std::move(towel));
    packing::ContainerConfig c;
    c.width_m = c.length_m = c.height_m = 0.10;
    model = std::make_unique<packing::PackingModel>(catalog, c, std::vector<std::size_t>{}, 1);
    packing::PackingState state(*model, {0, 1, 0}, 3);
    const auto place = [&](std::size_t object, int x, int y) {
      const auto& maps = model->object(object).orientations[0].maps;
      const packing::Placement p{object, 0, x, y, packing::placement_height(state.heightmap(), state.ny(), maps, x, y)};
      state.apply(*model, p);
    };
    place(0, 0, 0);
    place(1, 0, 0);
    place(0, 6, 6);
    episode_ = std::make_unique<packing::EpisodeResult>(packing::EpisodeResult{.final_state = state, .placements = {}, .decision_ms = {}, .settle_ms = {}, .contact_load_kg = std::nullopt});
  }
};

}  // namespace opapack::viz
