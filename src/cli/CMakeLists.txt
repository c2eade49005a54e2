file(GLOB CLI_SOURCES CONFIGURE_DEPENDS *.cpp)
list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# Everything but main() goes in a library so that tests can drive the commands in-process.
add_library(pumpsim_cli STATIC ${CLI_SOURCES})
target_link_libraries(pumpsim_cli
  PUBLIC pumpsim_core pumpsim_analytical pumpsim_dem pumpsim_validation Boost::program_options
  PRIVATE pumpsim_warnings)
add_executable(pumpsim main.cpp)
target_link_libraries(pumpsim PRIVATE pumpsim_cli pumpsim_warnings)
set_target_properties(pumpsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
