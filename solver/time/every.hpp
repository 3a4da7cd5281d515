// Events every `interval` seconds of simulated time (history samples, field dumps, checkpoints): the k-th is due once
// t ≥ k·interval, a rule of the time alone, so a run continued from restart.bin picks the count up where the run that
// wrote it left off.
#pragma once
#include <cstdint>

namespace tamale {

struct Every {
  Every(double interval_s, double t_now) : interval(interval_s) { skip_to(t_now); }
  double time() const { return static_cast<double>(next) * interval; }  ///< of the next event [s]
  bool due(double t) const { return interval > 0 && time() <= t * (1 + 1e-12); }
  void skip_to(double t) {
    while (due(t)) ++next;
  }
  double interval;
  std::int64_t next = 1;
};

}  // namespace tamale
