# Test suite: GoogleTest executables registered with ctest, labelled unit, verification or cli.
include(GoogleTest)

# tamale_add_test(NAME LABEL src...): one GoogleTest executable, each TEST registered as its own ctest test.
function(tamale_add_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main tamale::options tamale::warnings ${TAMALE_TEST_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       DISCOVERY_TIMEOUT 60)
endfunction()

if(TAMALE_BUILD_SOLVER)
  add_subdirectory(solver)
endif()
add_subdirectory(post)
add_subdirectory(render)
