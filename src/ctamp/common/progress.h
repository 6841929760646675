#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace ctamp {

/// A progress bar on stderr for long work (map builds, experiment runs). Draws only when
/// stderr is a terminal and `enabled` is true, at most ten times a second; silent otherwise.
/// Thread-compatible: call Update from one thread.
class Progress {
 public:
  /// @param label   what is being done, e.g. "kinmap left top/Oz1".
  /// @param total   the number of steps; Update takes values in [0, total].
  /// @param enabled false for --quiet.
  Progress(std::string label, std::size_t total, bool enabled = true);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Sets the number of finished steps and redraws when due.
  void Update(std::size_t done);
  /// Draws the final state and ends the line.
  void Finish();

 private:
  void Draw();

  std::string label_;
  std::size_t total_;
  std::size_t done_ = 0;
  bool active_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace ctamp
