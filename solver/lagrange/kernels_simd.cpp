// The element kernels over SIMD vectors of elements: solid_kernel.hpp's solid_element() and gas_kernel.hpp's
// gas_lagrange_element() and gas_force_element() with T = Pack, one lane per element of a colour (no two share a
// node, so the lanes scatter without conflict). Compiled once per instruction set (solver/CMakeLists.txt:
// TAMALE_SIMD_ISA = avx2 or avx512 with its -m flags and -ffp-contract=off); its entry points are
// tamale::simd_<isa>::run_solid_block, run_gas_lagrange_block and run_gas_force_block, chosen at run time by
// lagrange/simd_dispatch.cpp.
#include "solver/lagrange/gas_kernel.hpp"
#include "solver/lagrange/simd_pack.hpp"
#include "solver/lagrange/solid_kernel.hpp"

#ifndef TAMALE_SIMD_ISA
#error "compile this file with -DTAMALE_SIMD_ISA=<isa> (solver/CMakeLists.txt)"
#endif
#define TAMALE_SIMD_CAT2(a, b) a##b
#define TAMALE_SIMD_CAT(a, b) TAMALE_SIMD_CAT2(a, b)
#define TAMALE_SIMD_NS TAMALE_SIMD_CAT(simd_, TAMALE_SIMD_ISA)
// The flags must give Highway the target the dispatcher expects (HWY_AVX2 or HWY_AVX3).
static_assert(HWY_STATIC_TARGET == TAMALE_SIMD_HWY_TARGET, "the -m flags do not select the expected Highway target");

namespace tamale::HWY_NAMESPACE {
namespace {

template <HourglassKind H, bool Orthogonal, bool UpdateState>
void run(const SolidKernelData& d, const SolidKernelParams& p, int num_colors, const Index* offsets,
         const Index* elements, double dt) {
  for_each_colored_run(num_colors, offsets, elements, kPackLanes, [&](const Index* first, int count) noexcept {
    solid_element<H, Orthogonal, UpdateState>(d, p, dt, PackElements(d.conn, first, count));
  });
}

template <bool Orthogonal>
void run_gas_force(const GasKernelData& d, const GasKernelParams& p, int num_colors, const Index* offsets,
                   const Index* elements) {
  for_each_colored_run(num_colors, offsets, elements, kPackLanes, [&](const Index* first, int count) noexcept {
    gas_force_element<Orthogonal>(d, p, PackElements(d.conn, first, count));
  });
}

}  // namespace
}  // namespace tamale::HWY_NAMESPACE

namespace tamale::TAMALE_SIMD_NS {

/// The solid elements of one block, every hourglass form (as dispatch_solid_block_scalar chooses them).
void run_solid_block(const SolidKernelData& d, const SolidKernelParams& p, HourglassKind h, bool orthogonal,
                     bool update_state, int num_colors, const Index* offsets, const Index* elements, double dt) {
  with_hourglass_instance(h, orthogonal, [&]<HourglassKind H, bool Orthogonal>() {
    if (update_state)
      tamale::HWY_NAMESPACE::run<H, Orthogonal, true>(d, p, num_colors, offsets, elements, dt);
    else
      tamale::HWY_NAMESPACE::run<H, Orthogonal, false>(d, p, num_colors, offsets, elements, dt);
  });
}

/// The gas Lagrange kernel of one block's n elements (no scatter: runs of the block's list, in any order).
void run_gas_lagrange_block(const GasKernelData& d, const GasKernelParams& p, Index n, const Index* elements,
                            double dt_half, double dt) {
  const Index offsets[2] = {0, n};
  for_each_colored_run(1, offsets, elements, tamale::HWY_NAMESPACE::kPackLanes,
                       [&](const Index* first, int count) noexcept {
                         gas_lagrange_element(d, p, dt_half, dt, tamale::HWY_NAMESPACE::PackElements(d.conn, first, count));
                       });
}

/// The gas force kernel of one block, per colour.
void run_gas_force_block(const GasKernelData& d, const GasKernelParams& p, bool orthogonal, int num_colors,
                         const Index* offsets, const Index* elements) {
  if (orthogonal)
    tamale::HWY_NAMESPACE::run_gas_force<true>(d, p, num_colors, offsets, elements);
  else
    tamale::HWY_NAMESPACE::run_gas_force<false>(d, p, num_colors, offsets, elements);
}

}  // namespace tamale::TAMALE_SIMD_NS
