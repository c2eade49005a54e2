file(GLOB_RECURSE SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(pumpsim_analytical STATIC ${SOURCES})
target_link_libraries(pumpsim_analytical PUBLIC pumpsim_core PRIVATE pumpsim_warnings)
