// Errors thrown by the post-processing library. Only tamale-post's main turns them into exit codes:
// InputError (bad file, bad option value) -> 2, AnalysisError (no peak, too few extrema, window outside the
// signal) -> 1. Messages are one line and name the file and the problem.
#pragma once

#include <stdexcept>
#include <string>

namespace tamale::post {

/// The input cannot be read or is not a valid history (missing column, NaN, time not increasing, too short).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input is valid but the analysis cannot produce an answer (no peak, too few extrema, bad window).
class AnalysisError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tamale::post
