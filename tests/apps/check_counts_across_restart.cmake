# The run's counts survive a restart: CASE run straight to its end into OUT/straight, and again with a
# checkpoint at CHECKPOINT s, restarted from it into OUT/restarted. metrics.json of the restarted run must
# give the straight run's particles_initial, splits_total and wall_reflections (counted over the whole run,
# carried in the checkpoint), not counts from the restart point.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${EXE} run ${CASE} --out ${OUT}/straight --threads 2 --quiet ${ARGS} RESULT_VARIABLE rc
                OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "straight run failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${EXE} run ${CASE} --out ${OUT}/first --threads 2 --quiet --checkpoint-every ${CHECKPOINT}
                        ${ARGS} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "checkpointed run failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${EXE} run --restart ${OUT}/first/checkpoint_t${CHECKPOINT}.bin --out ${OUT}/restarted
                        --threads 2 --quiet RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "restarted run failed (${rc}): ${err}")
endif()
file(READ ${OUT}/straight/metrics.json a)
file(READ ${OUT}/restarted/metrics.json b)
foreach(key particles_initial splits_total wall_reflections wall_crossings particles_final)
  string(JSON va GET "${a}" ${key})
  string(JSON vb GET "${b}" ${key})
  if(NOT va STREQUAL vb)
    message(FATAL_ERROR "${key}: straight run ${va}, restarted run ${vb}")
  endif()
  message(STATUS "${key} = ${va} in both")
endforeach()
