# Helpers shared by the engine, the systems, plug-ins and the tests.

# swsph_add_test(NAME source.cpp [LABELS l1 l2] [THREADS 1 2])
# One doctest executable per test file (Taskflow's layout). With THREADS the test is registered once per
# thread count, with OMP_NUM_THREADS and SWSPH_TEST_THREADS set, so backend-templated tests run at 1 and 2.
function(swsph_add_test name source)
  cmake_parse_arguments(T "" "" "LABELS;THREADS;LIBS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE swsph_test_main swsph_systems ${T_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(NOT T_THREADS)
    set(T_THREADS 1)
  endif()
  foreach(n IN LISTS T_THREADS)
    add_test(NAME ${name}_t${n} COMMAND ${name})
    set_tests_properties(${name}_t${n} PROPERTIES
      ENVIRONMENT "OMP_NUM_THREADS=${n};SWSPH_TEST_THREADS=${n}"
      LABELS "${T_LABELS}")
  endforeach()
endfunction()

# swsph_add_plugin(NAME sources...): a plug-in library linked into the systems registry.
function(swsph_add_plugin name)
  add_library(swsph_plugin_${name} STATIC ${ARGN})
  target_link_libraries(swsph_plugin_${name} PUBLIC swsph_engine)
  set_property(GLOBAL APPEND PROPERTY SWSPH_PLUGINS ${name})
endfunction()
