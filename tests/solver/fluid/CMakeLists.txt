# Gas (Euler ALE) verification and unit tests.
tamale_add_test(tamale_fluid_tests verification sod_test.cpp conservation_test.cpp)
target_link_libraries(tamale_fluid_tests PRIVATE tamale::solver)
