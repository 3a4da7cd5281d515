# Solver tests: unit (one-piece behaviour), verification (physics against independent answers), cli.
set(TAMALE_TEST_LIBS tamale::solver_io)
tamale_add_test(tamale_solver_unit unit
  hex8_test.cpp coloring_test.cpp case_file_test.cpp time_test.cpp stress_update_test.cpp mesh_io_test.cpp)
tamale_add_test(tamale_solver_verification verification mechanics_test.cpp)
tamale_add_test(tamale_solver_cli cli cli_test.cpp)
target_compile_definitions(tamale_solver_cli PRIVATE TAMALE_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                           TAMALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tamale_solver_cli tamale)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fluid/CMakeLists.txt)
  add_subdirectory(fluid)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/passage/CMakeLists.txt)
  add_subdirectory(passage)
endif()
tamale_add_test(tamale_solver_robustness cli robustness_test.cpp)  # robustness (issue 15)
tamale_add_test(tamale_assumed_strain verification assumed_strain_test.cpp)
target_link_libraries(tamale_assumed_strain PRIVATE tamale_modal)  # the damped relaxation's frequency
include(${CMAKE_CURRENT_SOURCE_DIR}/loaded_machine_test.cmake)  # issue 14: the wait policy tamale run starts with
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fsi/CMakeLists.txt)
  add_subdirectory(fsi)  # the coupled model (issue 11)
endif()
add_subdirectory(inflow)  # the in-flow study (issue 12)
tamale_add_test(tamale_simd_kernel_test unit simd_kernel_test.cpp)  # issue 14: vectorised = scalar, bit for bit
tamale_add_test(tamale_modal_test verification modal_test.cpp)  # issue 13
target_link_libraries(tamale_modal_test PRIVATE tamale_modal)
