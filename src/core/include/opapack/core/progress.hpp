#pragma once
/// @file
/// A progress bar for long work: count, rate and ETA on one redrawn line of stderr. It draws
/// only when stderr is a terminal (or when forced), so logs and CI output stay clean.
/// tick() is thread-safe.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace opapack {

class ProgressBar {
 public:
  /// @param total number of units of work; @param label what is counted ("sequences").
  /// @param enabled draw at all; by default only when stderr is a terminal.
  ProgressBar(std::size_t total, std::string label, bool enabled = stderr_is_terminal());
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Marks `n` more units done and redraws at most ten times a second.
  void tick(std::size_t n = 1);
  /// Draws the final state and ends the line.
  void finish();

  static bool stderr_is_terminal();
  /// The line that would be drawn for `done` of `total` after `elapsed_s` seconds (for tests).
  static std::string format_line(const std::string& label, std::size_t done, std::size_t total,
                                 double elapsed_s, int width = 30);

 private:
  void draw(bool force);

  std::size_t total_;
  std::string label_;
  bool enabled_;
  bool finished_ = false;
  std::atomic<std::size_t> done_{0};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex mutex_;
};

}  // namespace opapack
