# Command-line behaviour of `swsph`: bad input gives a clear message and a non-zero exit; a bundled case runs.
set(SWSPH_CASES ${PROJECT_SOURCE_DIR}/cases)

function(swsph_cli_test name regex)
  add_test(NAME cli_${name} COMMAND swsph ${ARGN})
  set_tests_properties(cli_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
function(swsph_cli_fails name regex)
  # Must print `regex` and exit non-zero (the wrapper inverts the exit status check).
  add_test(NAME cli_${name} COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:swsph> "-DARGS=${ARGN}"
           "-DREGEX=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
endfunction()

swsph_cli_fails(missing_case "case file '/nonexistent/case.toml' does not exist" run /nonexistent/case.toml)
swsph_cli_fails(unknown_backend "unknown backend 'cuda'" run ${SWSPH_CASES}/dam_break_1d_dry/case.toml --backend cuda)
swsph_cli_fails(zero_threads "--threads must be at least 1, got 0" run ${SWSPH_CASES}/dam_break_1d_dry/case.toml --threads 0)
swsph_cli_fails(unknown_key "unknown key 'numerics.smoothing'" run ${SWSPH_CASES}/dam_break_1d_dry/case.toml --set numerics.smoothing=2)
swsph_cli_fails(bad_spacing "key 'fluid\\[0\\].spacing': expected a number > 0" run ${CMAKE_CURRENT_SOURCE_DIR}/bad_spacing.toml)
swsph_cli_fails(bad_kernel "key 'numerics.kernel'" run ${SWSPH_CASES}/dam_break_1d_dry/case.toml --set numerics.kernel=cubic)
swsph_cli_fails(syntax_error "syntax_error.toml:3:[0-9]+: TOML syntax error" run ${CMAKE_CURRENT_SOURCE_DIR}/syntax_error.toml)
swsph_cli_fails(bench_zero_threads "--threads must be at least 1" bench-search --sizes 100 --threads 0)
swsph_cli_test(run_dam_break_1d_dry "101 fluid particles.*depth_mean_absolute_error" run ${SWSPH_CASES}/dam_break_1d_dry/case.toml --out ${CMAKE_CURRENT_BINARY_DIR}/out_dry --threads 2 --backend tbb)
swsph_cli_test(info "registered systems:.*neighbour_search.*digraph" info --case ${SWSPH_CASES}/dam_break_1d_dry/case.toml)
