# libFuzzer targets for pumpsim's input parsing: the CSV loaders of the measurement, mix and
# circuit tables, the number-with-unit parsing of command-line flags, the corrected-model JSON and
# the DEM checkpoint readers (state file and checkpoint.json). A benchmark-style
# tool, not part of the test suite; scripts/fuzz.sh configures, builds and runs them:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DPUMPSIM_FUZZ=ON -DPUMPSIM_BUILD_TESTS=OFF
#   cmake --build build-fuzz --target pumpsim_fuzzers
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PUMPSIM_FUZZ needs clang++ and its libFuzzer runtime (Debian: clang-14, "
                      "libclang-rt-14-dev); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(PUMPSIM_SANITIZE)
  message(FATAL_ERROR "PUMPSIM_FUZZ brings its own sanitizers: configure it without PUMPSIM_SANITIZE")
endif()

set(PUMPSIM_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)

# The code under test (src/core, src/io) compiled again with coverage instrumentation for libFuzzer.
file(GLOB FUZZ_CORE_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/core/*.cpp ${PROJECT_SOURCE_DIR}/src/io/*.cpp)
add_library(pumpsim_core_fuzzing STATIC ${FUZZ_CORE_SOURCES})
target_include_directories(pumpsim_core_fuzzing PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(pumpsim_core_fuzzing PUBLIC ${PUMPSIM_FUZZ_SANITIZERS}
                       PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(pumpsim_core_fuzzing PUBLIC -fsanitize=address,undefined)
target_link_libraries(pumpsim_core_fuzzing
  PUBLIC fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE pumpsim_warnings)
target_compile_definitions(pumpsim_core_fuzzing PUBLIC PUMPSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The readers of model files and checkpoints (issue 21): the analytical models, the effects and the
# corrected-model loader, and the DEM engine with its checkpoint code, instrumented the same way.
file(GLOB FUZZ_MODEL_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/models/analytical/*.cpp ${PROJECT_SOURCE_DIR}/validation/effects/*.cpp
     ${PROJECT_SOURCE_DIR}/validation/diagnose/corrected_model.cpp
     ${PROJECT_SOURCE_DIR}/models/dem/engine/*.cpp ${PROJECT_SOURCE_DIR}/models/dem/contact/*.cpp
     ${PROJECT_SOURCE_DIR}/models/dem/output/checkpoint.cpp)
add_library(pumpsim_models_fuzzing STATIC ${FUZZ_MODEL_SOURCES})
target_compile_options(pumpsim_models_fuzzing PRIVATE -fsanitize=fuzzer-no-link -fno-math-errno)
target_link_libraries(pumpsim_models_fuzzing PUBLIC pumpsim_core_fuzzing OpenMP::OpenMP_CXX PRIVATE pumpsim_warnings)

add_custom_target(pumpsim_fuzzers)
foreach(name measurements mixes circuit number corrected_model checkpoint)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE pumpsim_models_fuzzing pumpsim_core_fuzzing pumpsim_warnings)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(pumpsim_fuzzers fuzz_${name})
endforeach()
