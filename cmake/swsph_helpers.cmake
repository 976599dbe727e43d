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
      PROCESSORS ${n}
      LABELS "${T_LABELS}")
  endforeach()
endfunction()

# swsph_add_plugin(NAME sources...): a plug-in library swsph_plugin_NAME; its namespace swsph::plugins::NAME
# must define register_plugin(engine::system_registry&), which swsph_plugin_list() calls from the generated list.
function(swsph_add_plugin name)
  add_library(swsph_plugin_${name} STATIC ${ARGN})
  target_link_libraries(swsph_plugin_${name} PUBLIC swsph_engine)
  set_property(GLOBAL APPEND PROPERTY SWSPH_PLUGINS ${name})
endfunction()

# swsph_plugin_list(): called once every plug-in has been added (after systems/, before apps/ and tests/).
# Generates <build>/generated/plugin_list.cpp, whose register_builtin_plugins() (systems/plugins/plugin_list.hpp)
# calls swsph::plugins::<name>::register_plugin for every plug-in in SWSPH_PLUGINS, and builds it into the
# library swsph_plugins (linked by the apps and the tests), so adding a plug-in edits no engine or app file.
function(swsph_plugin_list)
  get_property(plugins GLOBAL PROPERTY SWSPH_PLUGINS)
  set(SWSPH_PLUGIN_DECLARATIONS "")
  set(SWSPH_PLUGIN_CALLS "")
  foreach(p IN LISTS plugins)
    string(APPEND SWSPH_PLUGIN_DECLARATIONS
           "namespace swsph::plugins::${p} {\nvoid register_plugin(engine::system_registry& r);\n}\n")
    string(APPEND SWSPH_PLUGIN_CALLS "  ${p}::register_plugin(r);\n")
  endforeach()
  set(generated ${CMAKE_BINARY_DIR}/generated/plugin_list.cpp)
  configure_file(${PROJECT_SOURCE_DIR}/systems/plugins/plugin_list.cpp.in ${generated} @ONLY)
  add_library(swsph_plugins STATIC ${generated})
  target_link_libraries(swsph_plugins PUBLIC swsph_systems)
  foreach(p IN LISTS plugins)
    target_link_libraries(swsph_plugins PUBLIC swsph_plugin_${p})
  endforeach()
  list(JOIN plugins ", " shown)
  message(STATUS "swsph plug-ins: ${shown}")
endfunction()
