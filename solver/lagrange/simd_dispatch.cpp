// Run-time choice of the element kernels' instruction set, and the dispatch of the solid and gas kernels
// (lagrange/solid_kernel.hpp, lagrange/gas_kernel.hpp).
#include "solver/lagrange/simd_dispatch.hpp"

#include <hwy/targets.h>

#include <atomic>
#include <cstdlib>

#include "solver/core/error.hpp"
#include "solver/lagrange/gas_kernel.hpp"
#include "solver/lagrange/solid_kernel.hpp"

namespace tamale {

#if TAMALE_HAVE_SIMD_KERNELS
// The per-ISA entry points (lagrange/kernels_simd.cpp, one object per ISA).
#define TAMALE_DECLARE_SIMD_KERNELS(ns)                                                                             \
  namespace ns {                                                                                                    \
  void run_solid_block(const SolidKernelData& d, const SolidKernelParams& p, HourglassKind h, bool orthogonal,    \
                       bool update_state, int num_colors, const Index* offsets, const Index* elements, double dt); \
  void run_gas_lagrange_block(const GasKernelData& d, const GasKernelParams& p, Index n, const Index* elements,     \
                              double dt_half, double dt);                                                          \
  void run_gas_force_block(const GasKernelData& d, const GasKernelParams& p, bool orthogonal, int num_colors,      \
                           const Index* offsets, const Index* elements);                                           \
  }
TAMALE_DECLARE_SIMD_KERNELS(simd_avx2)
TAMALE_DECLARE_SIMD_KERNELS(simd_avx512)
#undef TAMALE_DECLARE_SIMD_KERNELS
#endif

namespace {

constexpr int kUnset = -1;
std::atomic<int> g_isa{kUnset};

bool cpu_runs(SimdIsa isa) {
#if TAMALE_HAVE_SIMD_KERNELS
  const std::int64_t targets = hwy::SupportedTargets();
  switch (isa) {
    case SimdIsa::Scalar:
      return true;
    case SimdIsa::Avx2:
      return (targets & HWY_AVX2) != 0;
    case SimdIsa::Avx512:
      return (targets & HWY_AVX3) != 0;
  }
  return false;
#else
  return isa == SimdIsa::Scalar;
#endif
}

SimdIsa choose_isa() {
  if (const char* env = std::getenv("TAMALE_SIMD"); env && *env) {
    const SimdIsa isa = parse_simd_isa(env, "environment variable TAMALE_SIMD");
    if (!cpu_runs(isa))
      throw InputError(std::string("environment variable TAMALE_SIMD=") + env +
                       ": this CPU or this build does not have it (available: scalar" +
                       (cpu_runs(SimdIsa::Avx2) ? ", avx2" : "") + (cpu_runs(SimdIsa::Avx512) ? ", avx512" : "") + ")");
    return isa;
  }
  return available_simd_isas().back();
}

}  // namespace

const char* simd_isa_name(SimdIsa isa) {
  switch (isa) {
    case SimdIsa::Scalar:
      return "scalar";
    case SimdIsa::Avx2:
      return "avx2";
    case SimdIsa::Avx512:
      return "avx512";
  }
  return "?";
}

SimdIsa parse_simd_isa(const std::string& name, const std::string& what) {
  for (SimdIsa isa : {SimdIsa::Scalar, SimdIsa::Avx2, SimdIsa::Avx512})
    if (name == simd_isa_name(isa)) return isa;
  throw InputError(what + ": unknown instruction set '" + name + "' (expected scalar, avx2 or avx512)");
}

std::vector<SimdIsa> available_simd_isas() {
  std::vector<SimdIsa> out;
  for (SimdIsa isa : {SimdIsa::Scalar, SimdIsa::Avx2, SimdIsa::Avx512})
    if (cpu_runs(isa)) out.push_back(isa);
  return out;
}

SimdIsa active_simd_isa() {
  int v = g_isa.load(std::memory_order_relaxed);
  if (v == kUnset) {
    v = static_cast<int>(choose_isa());
    g_isa.store(v, std::memory_order_relaxed);
  }
  return static_cast<SimdIsa>(v);
}

void set_simd_isa(SimdIsa isa) {
  if (!cpu_runs(isa))
    throw InputError(std::string("instruction set ") + simd_isa_name(isa) + " is not available on this CPU/build");
  g_isa.store(static_cast<int>(isa), std::memory_order_relaxed);
}

template <bool UpdateState>
void dispatch_solid_block(const SolidKernelData& d, const SolidBlock& b, double dt) {
#if TAMALE_HAVE_SIMD_KERNELS
  const SimdIsa isa = active_simd_isa();
  if (isa != SimdIsa::Scalar) {
    const SolidKernelParams p = SolidKernelParams::of(b);
    const auto run = isa == SimdIsa::Avx512 ? simd_avx512::run_solid_block : simd_avx2::run_solid_block;
    run(d, p, b.hourglass, b.hourglass_orthogonal, UpdateState, b.coloring.num_colors(), b.coloring.offsets(),
        b.coloring.elements(), dt);
    return;
  }
#endif
  dispatch_solid_block_scalar<UpdateState>(d, b, dt);
}

template void dispatch_solid_block<true>(const SolidKernelData&, const SolidBlock&, double);
template void dispatch_solid_block<false>(const SolidKernelData&, const SolidBlock&, double);

void dispatch_gas_lagrange_block(const GasKernelData& d, const GasBlock& b, double dt_half, double dt) {
#if TAMALE_HAVE_SIMD_KERNELS
  const SimdIsa isa = active_simd_isa();
  if (isa != SimdIsa::Scalar) {
    const auto run = isa == SimdIsa::Avx512 ? simd_avx512::run_gas_lagrange_block : simd_avx2::run_gas_lagrange_block;
    run(d, GasKernelParams::of(b), static_cast<Index>(b.elements.size()), b.elements.data(), dt_half, dt);
    return;
  }
#endif
  run_gas_lagrange_block_scalar(d, b, dt_half, dt);
}

void dispatch_gas_force_block(const GasKernelData& d, const GasBlock& b) {
#if TAMALE_HAVE_SIMD_KERNELS
  const SimdIsa isa = active_simd_isa();
  if (isa != SimdIsa::Scalar) {
    const auto run = isa == SimdIsa::Avx512 ? simd_avx512::run_gas_force_block : simd_avx2::run_gas_force_block;
    run(d, GasKernelParams::of(b), b.hourglass_orthogonal, b.coloring.num_colors(), b.coloring.offsets(),
        b.coloring.elements());
    return;
  }
#endif
  if (b.hourglass_orthogonal)
    run_gas_force_block_scalar<true>(d, b);
  else
    run_gas_force_block_scalar<false>(d, b);
}

}  // namespace tamale
