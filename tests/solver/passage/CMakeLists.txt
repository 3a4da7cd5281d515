# The reference compressor passage (issue 6): mesh tests (unit) and the coarse steady-flow run through the CLI; its
# outputs (surface pressure, steadiness columns, convergence), restart bit-identity and the derived dump fields.
tamale_add_test(tamale_passage_tests unit passage_mesh_test.cpp refined_passage_mesh_test.cpp)
target_link_libraries(tamale_passage_tests PRIVATE tamale::solver)
tamale_add_test(tamale_passage_cli cli steady_test.cpp restart_test.cpp outputs_test.cpp flow_fields_test.cpp
                refined_passage_run_test.cpp)
target_link_libraries(tamale_passage_cli PRIVATE tamale::solver)
target_compile_definitions(tamale_passage_cli PRIVATE TAMALE_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                           TAMALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tamale_passage_cli tamale)
