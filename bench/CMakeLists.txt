# Benchmarks (run by scripts/bench, never by ctest).
add_executable(tamale-bench bench_structure.cpp)
target_link_libraries(tamale-bench PRIVATE tamale::solver CLI11::CLI11 tamale::warnings)
# flow (issue 5): gas ALE step
add_executable(tamale-bench-fluid bench_fluid.cpp)
target_link_libraries(tamale-bench-fluid PRIVATE tamale::solver CLI11::CLI11 tamale::warnings)
