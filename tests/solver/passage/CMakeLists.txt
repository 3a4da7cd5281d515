# The reference compressor passage (issue 6): mesh tests (unit) and the coarse steady-flow run (verification).
tamale_add_test(tamale_passage_tests unit passage_mesh_test.cpp)
target_link_libraries(tamale_passage_tests PRIVATE tamale::solver)
