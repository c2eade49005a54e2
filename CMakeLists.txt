cmake_minimum_required(VERSION 3.18)
project(pumpsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PUMPSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PUMPSIM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(PUMPSIM_FUZZ "Build libFuzzer targets (needs clang)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(Boost 1.71 REQUIRED COMPONENTS program_options)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# Warnings for the project's own code only (targets call pumpsim_warnings()).
add_library(pumpsim_warnings INTERFACE)
target_compile_options(pumpsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)

if(PUMPSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)               # pumpsim_core: types, interface, registry, I/O
add_subdirectory(models/analytical) # pumpsim_analytical
add_subdirectory(models/dem)        # pumpsim_dem
add_subdirectory(validation)        # pumpsim_validation
add_subdirectory(src/cli)           # the pumpsim executable

if(PUMPSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(PUMPSIM_FUZZ)
  add_subdirectory(bench/fuzz)      # libFuzzer targets (clang), run by scripts/fuzz.sh
endif()
