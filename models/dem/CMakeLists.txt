file(GLOB_RECURSE SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(pumpsim_dem STATIC ${SOURCES})
target_link_libraries(pumpsim_dem PUBLIC pumpsim_core pumpsim_analytical OpenMP::OpenMP_CXX PRIVATE pumpsim_warnings)
