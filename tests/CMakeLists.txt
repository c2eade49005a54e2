find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One shared Catch2 main, compiled once.
add_library(pumpsim_catch_main STATIC catch_main.cpp)
target_link_libraries(pumpsim_catch_main PUBLIC Catch2::Catch2)
# Catch2's runner at -O1 in Release, as the tests' own files below: 33 -> 18 CPU-s to compile.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(pumpsim_catch_main PRIVATE -O1)
endif()
# In the sanitized build the runner, third-party code like the standard library, is not
# instrumented (the tests' own files and the libraries are): 39 -> 17 CPU-s to compile.
if(PUMPSIM_SANITIZE)
  target_compile_options(pumpsim_catch_main PRIVATE -O1 -fno-sanitize=all)
endif()

# One test executable per area (tests/<area>/*.cpp); each Catch2 TEST_CASE becomes a ctest test.
file(GLOB TEST_AREAS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${TEST_AREAS})
  # The golden outputs hold the Release build's bits (tests/golden/README.md): the sanitized build
  # runs other code (-O1, the baseline contact laws without FMA), so it does not compare them.
  if(area STREQUAL "golden" AND PUMPSIM_SANITIZE)
    continue()
  endif()
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area})
    file(GLOB_RECURSE AREA_SOURCES CONFIGURE_DEPENDS ${area}/*.cpp)
    if(AREA_SOURCES)
      add_executable(test_${area} ${AREA_SOURCES})
      target_link_libraries(test_${area} PRIVATE pumpsim_catch_main pumpsim_cli pumpsim_warnings)
      # The tests' own files at -O1 in an optimised build: what they compute is set-up and
      # assertions, the simulations run in the libraries (still -O3). Without FMA or fast-math the
      # level changes no floating-point result; it cuts the tests' compile time by about a third
      # (docs/reliability.md).
      if(CMAKE_BUILD_TYPE STREQUAL "Release")
        target_compile_options(test_${area} PRIVATE -O1)
      endif()
      target_compile_definitions(test_${area} PRIVATE PUMPSIM_BINARY="$<TARGET_FILE:pumpsim>")
      add_dependencies(test_${area} pumpsim)
      catch_discover_tests(test_${area} TEST_PREFIX "${area}: "
        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()
