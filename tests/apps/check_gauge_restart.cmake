# gauges.csv across a restart: runs CASE to 0.3 s straight into OUT/straight, and again into OUT/restarted
# with checkpoints every 0.1 s, then restarts the second run from its 0.1 s checkpoint into the same directory.
# Passes only if the restarted run's gauges.csv (rows before 0.1 s taken over from the file, the rest written
# again one row per output) equals the straight run's, line for line.
#   cmake -DEXE=<swsph> -DCASE=<case.toml with gauges> -DOUT=<dir> -P check_gauge_restart.cmake
if(NOT DEFINED EXE OR NOT DEFINED CASE OR NOT DEFINED OUT)
  message(FATAL_ERROR "usage: cmake -DEXE=<swsph> -DCASE=<case.toml> -DOUT=<dir> -P check_gauge_restart.cmake")
endif()
file(REMOVE_RECURSE "${OUT}")
set(common --set time.end=0.3 --set time.output_interval=0.05 --threads 1 --quiet)
foreach(run straight restarted)
  set(extra)
  if(run STREQUAL "restarted")
    set(extra --checkpoint-every 0.1)
  endif()
  execute_process(COMMAND "${EXE}" run "${CASE}" --out "${OUT}/${run}" ${common} ${extra}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the ${run} run exited with '${rc}':\n${out}${err}")
  endif()
endforeach()
execute_process(COMMAND "${EXE}" run --restart "${OUT}/restarted/checkpoint_t0.1.bin" --out "${OUT}/restarted"
                        --threads 1 --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the restart exited with '${rc}':\n${out}${err}")
endif()
file(STRINGS "${OUT}/straight/gauges.csv" a)
file(STRINGS "${OUT}/restarted/gauges.csv" b)
list(LENGTH a na)
list(LENGTH b nb)
if(na LESS 7)
  message(FATAL_ERROR "the straight run's gauges.csv has ${na} lines (a header and 7 outputs expected)")
endif()
if(NOT a STREQUAL b)
  message(FATAL_ERROR "gauges.csv differs after the restart (${na} lines straight, ${nb} restarted)")
endif()
message(STATUS "gauges.csv: ${na} lines, identical after a restart at 0.1 s")
