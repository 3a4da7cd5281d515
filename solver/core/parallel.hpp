// The one place that knows about OpenMP. Kernels are plain callables over one index; they hold no pragmas.
// Determinism: colours are visited in order with a barrier between them, and every reduction sums fixed-size chunks
// in a fixed order, so results are bit-identical for any OMP_NUM_THREADS.
#pragma once
#include <omp.h>

#include <algorithm>
#include <array>
#include <vector>

#include "solver/core/types.hpp"

namespace tamale {

/// Below this many items a loop runs on one thread: with the wait policy tamale runs with (threads sleep after ~10 us
/// at a barrier, core/omp_runtime.hpp) waking a thread costs 5-10 us here, more than the vectorised kernels' work on a
/// few thousand elements or nodes (the 532-element blade's step: 100 us on one thread, 185 us on two at a threshold of
/// 512, 100 us on two at 4096; scripts/bench). Serial and threaded execution visit the same colours and chunks in the
/// same order, so results do not depend on this switch. Default 4096; the environment's TAMALE_PARALLEL_MIN_ITEMS
/// (read once) overrides it: the test suite sets 512, so that its small meshes run threaded and their thread-count
/// independence is checked (tests/CMakeLists.txt). A malformed value throws InputError on the first call, which
/// programs make before any loop (the `tamale` CLI reports it as bad input, exit 2).
Index parallel_min_items();
inline constexpr Index kDefaultParallelMinItems = 4096;

/// Calls body(e) for every element of the colouring (mesh/coloring.hpp's Coloring: num_colors(), size(c),
/// element(c, k)); elements of one colour run concurrently. A template, so that core/ needs nothing of mesh/.
template <class Colouring, class Body>
void for_each_colored_element(const Colouring& coloring, Body&& body) {
  Index total = 0;
  for (int c = 0; c < coloring.num_colors(); ++c) total += coloring.size(c);
#pragma omp parallel if (total >= parallel_min_items())
  for (int c = 0; c < coloring.num_colors(); ++c) {
    const Index n = coloring.size(c);
#pragma omp for schedule(static)
    for (Index k = 0; k < n; ++k) body(coloring.element(c, k));
  }
}

/// Calls body(first, count) for consecutive runs of at most `width` elements of each colour (colour c is
/// elements[offsets[c] .. offsets[c+1])); the runs of one colour run concurrently. The runs depend on the colouring and
/// the width alone, never on the thread count. Raw arrays, so that kernels compiled per instruction set can call it.
template <class Body>
void for_each_colored_run(int num_colors, const Index* offsets, const Index* elements, int width, Body&& body) {
  const Index total = offsets[num_colors] - offsets[0];
#pragma omp parallel if (total >= parallel_min_items())
  for (int c = 0; c < num_colors; ++c) {
    const Index first = offsets[c], n = offsets[c + 1] - first;
    const Index runs = (n + width - 1) / width;
#pragma omp for schedule(static)
    for (Index k = 0; k < runs; ++k)
      body(elements + first + k * width, static_cast<int>(std::min<Index>(width, n - k * width)));
  }
}

/// Calls body(i) for i in [0, n) concurrently (when n >= min_items: a loop of costly items may ask for fewer).
template <class Body>
void parallel_for(Index n, Body&& body, Index min_items = parallel_min_items()) {
#pragma omp parallel for schedule(static) if (n >= min_items)
  for (Index i = 0; i < n; ++i) body(i);
}

/// Chunk size of deterministic reductions: independent of the thread count by construction.
inline constexpr Index kReductionChunk = 2048;

/// Sums N quantities over i in [0, n): body(i, acc) adds into acc[0..N). Each fixed chunk is summed serially, then the
/// chunk sums are added in chunk order, so the result does not depend on the number of threads.
/// `scratch` holds the chunk partials; it is resized only when it is too small (keep it resident across steps).
template <int N, class Body>
std::array<double, N> deterministic_sum(Index n, std::vector<std::array<double, N>>& scratch, Body&& body) {
  const Index nchunks = (n + kReductionChunk - 1) / kReductionChunk;
  if (scratch.size() < static_cast<std::size_t>(nchunks)) scratch.resize(nchunks);
#pragma omp parallel for schedule(static) if (nchunks > 1)
  for (Index c = 0; c < nchunks; ++c) {
    std::array<double, N> acc{};
    const Index end = std::min(n, (c + 1) * kReductionChunk);
    for (Index i = c * kReductionChunk; i < end; ++i) body(i, acc);
    scratch[c] = acc;
  }
  std::array<double, N> total{};
  for (Index c = 0; c < nchunks; ++c)
    for (int k = 0; k < N; ++k) total[k] += scratch[c][k];
  return total;
}

}  // namespace tamale
