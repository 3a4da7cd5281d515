# Gas (Euler ALE) verification and input tests.
tamale_add_test(tamale_fluid_tests verification sod_test.cpp conservation_test.cpp pulse_test.cpp rotating_test.cpp acoustic_test.cpp hourglass_basis_test.cpp one_thread.cpp)
target_link_libraries(tamale_fluid_tests PRIVATE tamale::solver)
tamale_add_test(tamale_fluid_cli cli bad_input_test.cpp consistency_test.cpp)
target_link_libraries(tamale_fluid_cli PRIVATE tamale::solver)
target_compile_definitions(tamale_fluid_cli PRIVATE TAMALE_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                           TAMALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tamale_fluid_cli tamale)
# The outflow's backflow treatment (boundary.outflow.backflow): known answers on ducts, key validation.
tamale_add_test(tamale_outflow_backflow verification outflow_backflow_test.cpp)
target_link_libraries(tamale_outflow_backflow PRIVATE tamale::solver_io)
target_compile_definitions(tamale_outflow_backflow PRIVATE TAMALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
