add_executable(custom_pipeline main.cpp)
target_link_libraries(custom_pipeline PRIVATE swsph_plugins CLI11::CLI11 spdlog::spdlog)
set_target_properties(custom_pipeline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps)
