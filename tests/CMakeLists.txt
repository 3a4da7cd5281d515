# Test suite: GoogleTest executables registered with ctest, labelled unit, verification or cli.
include(GoogleTest)

# tamale_add_test(NAME LABEL src...): one GoogleTest executable, each TEST registered as its own ctest test.
function(tamale_add_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main tamale::options tamale::warnings ${TAMALE_TEST_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  # One OpenMP thread per test process: ctest runs tests side by side, and oversubscribed OpenMP barriers are slow.
  # Tests of threading ask for their thread count explicitly (tamale run --threads N). TAMALE_PARALLEL_MIN_ITEMS=512:
  # loops of 512 items and more run threaded (the default, 4096, would leave the tests' small meshes on one thread,
  # and their 1-against-2-thread comparisons would check nothing; solver/core/parallel.hpp).
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT "OMP_NUM_THREADS=1;TAMALE_PARALLEL_MIN_ITEMS=512"
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

if(TAMALE_BUILD_SOLVER)
  add_subdirectory(solver)
  add_subdirectory(fuzz)  # robustness (issue 15): tamale_fuzz
endif()
add_subdirectory(post)
add_subdirectory(render)

# The README's first command, end to end on the binaries of this build (no setup, no build; about 4 minutes on 2
# cores): every run of the first look, the report and its figures. It once failed after the passage on a case key.
if(TAMALE_BUILD_SOLVER)
  add_test(NAME demo_first_look
           COMMAND env TAMALE_BUILD_DIR=${PROJECT_BINARY_DIR} DEMO_OUT=${PROJECT_BINARY_DIR}/demo-test
                   ${PROJECT_SOURCE_DIR}/scripts/demo)
  set_tests_properties(demo_first_look PROPERTIES LABELS cli TIMEOUT 1200)
endif()
