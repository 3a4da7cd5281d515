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
