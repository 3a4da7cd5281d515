# The in-flow study (issue 12): the coupled passage's phases, relaxed.bin, and the sign of the aerodynamic damping.
tamale_add_test(tamale_inflow_cli cli inflow_test.cpp)
target_link_libraries(tamale_inflow_cli PRIVATE tamale::post)
target_compile_definitions(tamale_inflow_cli PRIVATE TAMALE_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                           TAMALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tamale_inflow_cli tamale tamale-post)
