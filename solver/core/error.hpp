// The solver library's exceptions. The library throws; only main() chooses exit codes
// (0 ok, 1 failed run, 2 bad input).
#pragma once
#include <stdexcept>
#include <string>

namespace tamale {

/// Bad input: case file, command line, mesh file. Reported before any work is done (exit code 2).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The simulation failed while running: inverted element, non-finite value (exit code 1).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tamale
