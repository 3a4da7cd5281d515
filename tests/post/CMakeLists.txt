# post tests: unit (each module), verification (known-answer signals of the issue), cli (tamale-post on the
# synthetic reference runs in tests/data/post, written by make_reference.cpp).
set(TAMALE_TEST_LIBS tamale::post)
tamale_add_test(tamale_post_unit unit test_series.cpp test_spectrum.cpp test_fit.cpp test_compare.cpp test_riemann.cpp
  test_line_csv.cpp)
tamale_add_test(tamale_post_verification verification test_mode_filter.cpp test_damping.cpp test_solver_reference.cpp
  test_interface_work.cpp test_baseline.cpp)
target_compile_definitions(tamale_post_verification PRIVATE TAMALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# tamale-post figures with damping's mode options (FigureOptions::analysis): once post/ builds tamale::post_figures.
if(TARGET tamale::post_figures)
  tamale_add_test(tamale_post_figure_modes verification test_figure_modes.cpp)
  target_link_libraries(tamale_post_figure_modes PRIVATE tamale::post_figures)
endif()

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

# figures takes damping's mode options (--mode-names beside its own --names for the runs' legend) and draws only the
# modes they select; damping takes --mode-names as well as --names.
if(TARGET tamale::post_figures)
  add_test(NAME post_cli_figures_mode_options COMMAND ${post_cli} figures ${post_data}/reference-run
    ${post_data}/reference-flow -o ${PROJECT_BINARY_DIR}/tests/post_figures_mode_options --names vac,fl
    --mode-names bending --max-modes 1 --width 320 --height 200)
  set_tests_properties(post_cli_figures_mode_options PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "fig11_impulse_bending_filtered.png [^\n]*ζ_a = 0.001301 " FAIL_REGULAR_EXPRESSION "torsion")
endif()
# damping --baseline (post/baseline.hpp) takes only an unimpulsed in-flow twin of the flow run; the synthetic pair
# is no flow run, so it is refused as input (exit 2) with both files named.
post_cli_test(damping_baseline_refused 2 damping --vacuum ${post_data}/reference-run --flow ${post_data}/reference-flow
  --baseline ${post_data}/reference-run)
add_test(NAME post_cli_damping_baseline_says_why COMMAND ${post_cli} damping --vacuum ${post_data}/reference-run
  --flow ${post_data}/reference-flow --baseline ${post_data}/reference-run)
set_tests_properties(post_cli_damping_baseline_says_why PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "reference-flow/history.csv less baseline [^ ]*reference-run/history.csv: the baseline is not a flow run")
add_test(NAME post_cli_damping_mode_names COMMAND ${post_cli} damping --vacuum ${post_data}/reference-run
  --flow ${post_data}/reference-flow --mode-names bending --max-modes 1)
set_tests_properties(post_cli_damping_mode_names PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "zeta_a = zeta_tot - zeta_v \\(eq. 22\\) \\| 0.001301 " FAIL_REGULAR_EXPRESSION "mode2|\\| bending \\| torsion")

# A real solver run (tests/data/solver-reference, see its README.md): the chain finds bending and torsion and exits
# 0; with every peak kept (the original failure: a weak high mode aborted the analysis) it still exits 0.
set(solver_reference ${PROJECT_SOURCE_DIR}/tests/data/solver-reference)
post_cli_test(solver_reference_modes 0 modes ${solver_reference} --names bending,torsion)
post_cli_test(solver_reference_every_peak 0 modes ${solver_reference} --names bending,torsion --min-peak 0)
add_test(NAME post_cli_solver_reference_table2 COMMAND ${post_cli} modes ${solver_reference} --names bending,torsion)
set_tests_properties(post_cli_solver_reference_table2 PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "\\| 0 \\| 11[0-9][0-9][.0-9]* \\| [0-9.]+ \\| 2[6-9][0-9][0-9][.0-9]* \\| [0-9.]+ \\|")

# A fresh solver run held against the stored reference: the same frozen case for 1.1 ms (~7 s on one core), its
# histories over t <= 1 ms (the last sample of a run follows a step clipped to end_s, so it is left out) within
# rtol 1e-6 of each column's largest |value| (atol 1e-12). Same binary: identical to the CSV's 10 digits;
# the tolerance allows for another compiler or CPU (FMA, libm), while a 1e-3 change of hourglass_q moves the tip
# history by 1.4e-4 of its maximum and fails. See tests/data/solver-reference/README.md.
if(TARGET tamale)
  set(fresh ${PROJECT_BINARY_DIR}/tests/solver-reference-fresh)
  add_test(NAME post_solver_reference_compare
    COMMAND sh -c "rm -rf \"$2\" && \"$0\" run \"$3/case.toml\" -o \"$2\" -q --threads 1 --set time.end_s=0.0011 && \"$1\" compare \"$3\" \"$2\" --rtol 1e-6 --atol 1e-12 --t-end 0.001 --history-only"
            $<TARGET_FILE:tamale> ${post_cli} ${fresh} ${solver_reference})
  set_tests_properties(post_solver_reference_compare PROPERTIES LABELS "cli;verification" TIMEOUT 120
    ENVIRONMENT OMP_NUM_THREADS=1)
  add_dependencies(tamale_post_verification tamale)
endif()
