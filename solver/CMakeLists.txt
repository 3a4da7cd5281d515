# solver/: the numerics library (no VTK), the I/O library (VTK, toml++, JSON) and the `tamale` CLI.
add_library(tamale_solver
  mesh/hex_mesh.cpp
  mesh/coloring.cpp
  mesh/generators.cpp
  lagrange/lagrange_step.cpp
  io/case_file.cpp
  io/config.cpp
  io/atomic_file.cpp
  io/run_record.cpp
  boundary/periodic.cpp
  ale/topology.cpp
  ale/advect.cpp
  io/flow_config.cpp
  time/dynamic_relaxation.cpp
)
add_library(tamale::solver ALIAS tamale_solver)
target_link_libraries(tamale_solver
  PUBLIC tamale::options OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE tamale::warnings tomlplusplus::tomlplusplus OpenSSL::Crypto Eigen3::Eigen)

add_library(tamale_solver_io
  io/vtu_io.cpp
  driver.cpp
  flow_driver.cpp
  io/line_probe.cpp
  io/run_writer.cpp
)
add_library(tamale::solver_io ALIAS tamale_solver_io)
target_link_libraries(tamale_solver_io
  PUBLIC tamale::solver
  PRIVATE tamale::warnings VTK::CommonCore VTK::CommonDataModel VTK::IOXML Eigen3::Eigen)

add_executable(tamale app/main.cpp)
target_link_libraries(tamale PRIVATE tamale::solver_io CLI11::CLI11 tamale::warnings)

# flow (issue 5): fluid-passage mesh generators
target_sources(tamale_solver PRIVATE mesh/fluid_generators.cpp)

# passage (issue 6): the blade passage mesh
target_sources(tamale_solver PRIVATE mesh/passage_generator.cpp)

# passage (issue 6): restart state, flow outputs (surface pressure, derived fields, residual)
target_sources(tamale_solver PRIVATE io/restart.cpp lagrange/solver_state.cpp)
target_sources(tamale_solver_io PRIVATE io/flow_outputs.cpp)
target_sources(tamale_solver PRIVATE io/run_directory.cpp)  # robustness (issue 15): the run directory

# issue 14: the OpenMP wait policy set before main runs (re-execution)
target_sources(tamale_solver PRIVATE core/omp_runtime.cpp)

# issue 11: the fluid-structure slide surface (eq. 19) and the air mesh that follows the blade
target_sources(tamale_solver PRIVATE fsi/slide_surface.cpp)
target_sources(tamale_solver PRIVATE fsi/reference_motion.cpp mesh/column_generator.cpp)
target_sources(tamale_solver PRIVATE core/state_io.cpp)  # issue 11: the numerics save their state without io/
target_sources(tamale_solver PRIVATE lagrange/subcycle.cpp)  # issue 14: structural subcycling of the coupled model

# issue 14: the solid and gas element kernels vectorised across the elements of a colour (Google Highway), compiled
# once per instruction set with its own -m flags and chosen at run time (lagrange/simd_dispatch.cpp). -ffp-contract=off: no
# fused multiply-add, so each lane rounds as the scalar kernel does (bit-identical results on every ISA). The per-ISA
# objects take the include paths and C++ standard, not tamale::options (TAMALE_NATIVE's -march must not override
# their flags).
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
target_sources(tamale_solver PRIVATE lagrange/simd_dispatch.cpp)
target_link_libraries(tamale_solver PRIVATE PkgConfig::HWY)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(tamale_simd_flags_avx2 -march=haswell -maes -mpclmul -mtune=generic)
  set(tamale_simd_target_avx2 HWY_AVX2)
  set(tamale_simd_flags_avx512 -march=skylake-avx512 -mtune=generic)
  set(tamale_simd_target_avx512 HWY_AVX3)
  foreach(isa avx2 avx512)
    add_library(tamale_kernels_${isa} OBJECT lagrange/kernels_simd.cpp)
    set_target_properties(tamale_kernels_${isa} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_features(tamale_kernels_${isa} PRIVATE cxx_std_20)
    target_include_directories(tamale_kernels_${isa} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_options(tamale_kernels_${isa} PRIVATE ${tamale_simd_flags_${isa}} -ffp-contract=off)
    target_compile_definitions(tamale_kernels_${isa} PRIVATE TAMALE_SIMD_ISA=${isa}
                               TAMALE_SIMD_HWY_TARGET=${tamale_simd_target_${isa}})
    target_link_libraries(tamale_kernels_${isa} PRIVATE OpenMP::OpenMP_CXX PkgConfig::HWY tamale::warnings)
    target_sources(tamale_solver PRIVATE $<TARGET_OBJECTS:tamale_kernels_${isa}>)
  endforeach()
  target_compile_definitions(tamale_solver PRIVATE TAMALE_HAVE_SIMD_KERNELS=1)
else()
  target_compile_definitions(tamale_solver PRIVATE TAMALE_HAVE_SIMD_KERNELS=0)
endif()

# issue 13: modal analysis about the steady rotating state (Spectra on Eigen; numerics only, so the studies use it
# for the damped relaxation's frequency) and the `tamale modal` command
add_library(tamale_modal_core modal/modal.cpp)
target_link_libraries(tamale_modal_core
  PUBLIC tamale::solver
  PRIVATE tamale::warnings Eigen3::Eigen)
target_link_libraries(tamale_solver_io PRIVATE tamale_modal_core)
add_library(tamale_modal modal/modal_command.cpp)
target_link_libraries(tamale_modal
  PUBLIC tamale::solver_io tamale_modal_core
  PRIVATE tamale::warnings Eigen3::Eigen CLI11::CLI11 tamale_campbell)
target_link_libraries(tamale PRIVATE tamale_modal)
