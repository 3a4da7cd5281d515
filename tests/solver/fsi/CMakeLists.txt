# The coupled model (issue 11): the slide surface's unit behaviour and the column against its exact answer.
tamale_add_test(tamale_fsi_unit unit slide_surface_test.cpp reference_motion_test.cpp)
target_link_libraries(tamale_fsi_unit PRIVATE tamale::solver)
tamale_add_test(tamale_fsi_verification verification column_test.cpp)
target_link_libraries(tamale_fsi_verification PRIVATE tamale::post)
target_compile_definitions(tamale_fsi_verification PRIVATE TAMALE_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                           TAMALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tamale_fsi_verification tamale)
tamale_add_test(tamale_fsi_cli cli coupled_passage_test.cpp)
target_link_libraries(tamale_fsi_cli PRIVATE tamale::post)
target_compile_definitions(tamale_fsi_cli PRIVATE TAMALE_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                           TAMALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tamale_fsi_cli tamale)
# issue 14: structural subcycling against the single step, the exact column, energy, threads and restart
tamale_add_test(tamale_fsi_subcycle verification subcycle_test.cpp)
target_link_libraries(tamale_fsi_subcycle PRIVATE tamale::post nlohmann_json::nlohmann_json)
target_compile_definitions(tamale_fsi_subcycle PRIVATE TAMALE_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                           TAMALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tamale_fsi_subcycle tamale)
