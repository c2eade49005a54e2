# Core library: units, mix and rheology, circuits, cases, pressure breakdown, the model interface
# and registry (src/core), and CSV, output and plot I/O (src/io).
file(GLOB PUMPSIM_CORE_SOURCES CONFIGURE_DEPENDS core/*.cpp io/*.cpp)
add_library(pumpsim_core STATIC ${PUMPSIM_CORE_SOURCES})
target_include_directories(pumpsim_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pumpsim_core
  PUBLIC fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE pumpsim_warnings)
target_compile_definitions(pumpsim_core PUBLIC PUMPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
