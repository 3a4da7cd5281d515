// Progress lines on stderr at a bounded wall-clock rate (silenced by --quiet).
#pragma once
#include <chrono>
#include <cstdio>
#include <string>

namespace tamale {

class Progress {
 public:
  Progress(bool quiet, double interval_s) : quiet_(quiet), interval_(interval_s), start_(clock::now()), last_(start_) {}

  /// Prints "label  t = … / … ms  step …  dt … s  ETA … s" when the interval has passed (or `force`).
  void report(const std::string& label, double t, double t_end, long step, double dt, bool force = false) {
    if (quiet_) return;
    const auto now = clock::now();
    if (!force && std::chrono::duration<double>(now - last_).count() < interval_) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - phase_start_).count();
    const double eta = t > phase_t0_ ? wall * (t_end - t) / (t - phase_t0_) : 0.0;
    std::fprintf(stderr, "[tamale] %-8s t = %9.4f / %.4f ms  step %8ld  dt %.3e s  ETA %6.1f s\n", label.c_str(),
                 t * 1e3, t_end * 1e3, step, dt, eta);
  }
  void start_phase(double t0) {
    phase_start_ = clock::now();
    phase_t0_ = t0;
  }
  void message(const std::string& text) const {
    if (!quiet_) std::fprintf(stderr, "[tamale] %s\n", text.c_str());
  }
  double elapsed() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

 private:
  using clock = std::chrono::steady_clock;
  bool quiet_;
  double interval_;
  clock::time_point start_, last_, phase_start_ = clock::now();
  double phase_t0_ = 0;
};

}  // namespace tamale
