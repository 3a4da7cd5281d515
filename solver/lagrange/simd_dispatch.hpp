// The instruction set of the vectorised element kernels, chosen once per process at run time (issue 14).
//
// The kernels are built for AVX-512 and AVX2 (x86-64; solver/CMakeLists.txt compiles lagrange/kernels_simd.cpp
// once per ISA), and the scalar kernel runs everywhere. The active ISA is the best the CPU has (Highway's
// hwy::SupportedTargets()), or the environment's TAMALE_SIMD (scalar, avx2, avx512; an ISA the CPU or the build lacks
// is an error, not a silent fallback). All give the same bits: a lane does the scalar arithmetic.
#pragma once
#include <string>
#include <vector>

namespace tamale {

enum class SimdIsa { Scalar, Avx2, Avx512 };

const char* simd_isa_name(SimdIsa isa);
/// The ISAs this build has and this CPU runs, scalar first.
std::vector<SimdIsa> available_simd_isas();
/// The kernels' ISA: TAMALE_SIMD if set (throws InputError naming it when unknown or unavailable), else the best.
SimdIsa active_simd_isa();
/// Sets the kernels' ISA for the process (tests, benchmarks); throws InputError when it is not available.
void set_simd_isa(SimdIsa isa);
/// Parses "scalar", "avx2", "avx512"; throws InputError naming `what` otherwise.
SimdIsa parse_simd_isa(const std::string& name, const std::string& what);

}  // namespace tamale
