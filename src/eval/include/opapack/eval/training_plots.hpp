#pragma once
/// @file
/// Training curves of train folders (`opapack plot-training`).

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace opapack::eval {

/// One SVG of the runs' training curves against environment steps, two panels a row: mean
/// return, compactness, the share of episodes with no avoidance penalty and fragile objects
/// loaded per episode (empty for a run whose train.json has lambda 0), each over the last 100
/// episodes. `runs` holds (label, train folder with metrics.csv).
/// @throws Error(kInput) naming the file for a missing or bad metrics.csv or a train.json that
///         is not JSON.
std::string training_curves_svg(const std::vector<std::pair<std::string, std::filesystem::path>>& runs, const std::string& title);

}  // namespace opapack::eval
