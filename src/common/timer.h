#pragma once
// Wall-clock timing of pipeline stages, reported by `topomatch info` and bench/.

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace topomatch {

/// Named stage durations in milliseconds, in the order they ran.
struct StageTimes {
  std::vector<std::pair<std::string, double>> stages;

  void add(std::string name, double ms) { stages.emplace_back(std::move(name), ms); }
  double total() const {
    double t = 0;
    for (const auto& s : stages) t += s.second;
    return t;
  }
};

class Stopwatch {
public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  /// Milliseconds since construction or the last lap().
  double lap() {
    auto now = std::chrono::steady_clock::now();
    double ms = std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
    return ms;
  }

private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace topomatch
