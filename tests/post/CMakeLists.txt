# post tests: unit (each module), verification (known-answer signals of the issue), cli (tamale-post on the
# synthetic reference runs in tests/data/post, written by make_reference.cpp).
set(TAMALE_TEST_LIBS tamale::post)
tamale_add_test(tamale_post_unit unit test_series.cpp test_spectrum.cpp test_fit.cpp test_compare.cpp)
tamale_add_test(tamale_post_verification verification test_mode_filter.cpp test_damping.cpp)

add_executable(tamale_post_make_reference make_reference.cpp)
target_link_libraries(tamale_post_make_reference PRIVATE tamale::post tamale::options tamale::warnings)
set_target_properties(tamale_post_make_reference PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

set(post_data ${PROJECT_SOURCE_DIR}/tests/data/post)
set(post_cli $<TARGET_FILE:tamale-post>)
# name, expected exit code, arguments...
function(post_cli_test name code)
  add_test(NAME post_cli_${name} COMMAND sh -c "\"$0\" \"$@\"; rc=$?; [ $rc -eq ${code} ] || { echo \"exit $rc, expected ${code}\"; exit 1; }" ${post_cli} ${ARGN})
  set_tests_properties(post_cli_${name} PROPERTIES LABELS cli)
endfunction()

post_cli_test(help 0 --help)
post_cli_test(no_subcommand 2)
post_cli_test(modes_reference 0 modes ${post_data}/reference-run --names bending,torsion --json ${PROJECT_BINARY_DIR}/tests/post_modes.json)
post_cli_test(damping_reference 0 damping --vacuum ${post_data}/reference-run --flow ${post_data}/reference-flow --json -)
post_cli_test(compare_identical 0 compare ${post_data}/reference-run ${post_data}/reference-run)
post_cli_test(compare_changed_fails 1 compare ${post_data}/reference-run ${post_data}/changed-run)
# The jittered grid is resampled; the envelope zeta moves by ~0.15 % with the grid, hence rtol 5e-3.
post_cli_test(compare_resampled 0 compare ${post_data}/clean-run ${post_data}/clean-nonuniform.csv --rtol 5e-3)
post_cli_test(bad_nan 2 modes ${post_data}/bad-nan.csv)
post_cli_test(bad_time 2 modes ${post_data}/bad-time.csv)
post_cli_test(missing_column 2 modes ${post_data}/reference-run --column nope)
post_cli_test(bad_window_syntax 2 modes ${post_data}/reference-run --window bending=1)
post_cli_test(window_outside 1 modes ${post_data}/reference-run --window 2=0.001:0.5)

# The readable diff names the failing quantity; the table layouts are the paper's.
add_test(NAME post_cli_compare_diff_names_quantity COMMAND ${post_cli} compare ${post_data}/reference-run ${post_data}/changed-run)
set_tests_properties(post_cli_compare_diff_names_quantity PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "mode2 zeta \\(envelope\\) [^\n]*FAIL")
add_test(NAME post_cli_modes_table2_layout COMMAND ${post_cli} modes ${post_data}/reference-run ${post_data}/reference-flow)
set_tests_properties(post_cli_modes_table2_layout PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "\\| RPM \\| mode1 frequency \\[Hz\\] \\| mode1 standard deviation \\[Hz\\]")
add_test(NAME post_cli_damping_table4_layout COMMAND ${post_cli} damping --vacuum ${post_data}/reference-run --flow ${post_data}/reference-flow)
set_tests_properties(post_cli_damping_table4_layout PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "zeta_a = zeta_tot - zeta_v \\(eq. 22\\) \\| 0.0013[0-9]* [^|]*\\| 0.00[45]")
