cmake_minimum_required(VERSION 3.25)
project(adas_cosim VERSION 0.1.0 LANGUAGES C CXX)

# Fully virtual ADAS prototyping: FMI 2.0 master, FIP tool coupling, SUMO traffic, ODE vehicle, SystemC VP.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(ADAS_FMU_DIR ${PROJECT_BINARY_DIR}/fmus CACHE INTERNAL "where FMUs are packaged")

option(ADAS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ADAS_BUILD_BENCH "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
# libzip via pkg-config: its CMake package file wants the zipcmp tools installed too.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# libcivetweb-dev: the live view's HTTP + WebSocket server. Debian's civetweb CMake package also wants the
# civetweb program installed, so the library is found directly.
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
add_library(civetweb::civetweb UNKNOWN IMPORTED)
set_target_properties(civetweb::civetweb PROPERTIES IMPORTED_LOCATION ${CIVETWEB_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${CIVETWEB_INCLUDE_DIR})

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(adas_sanitize) # ADAS_SANITIZE=address;undefined|thread, before any target
include(adas_allocator) # ADAS_ALLOCATOR=jemalloc|system
include(adas_fmu)
include(fip_fmu)
include(adas_test_nets)

# ADAS_FUZZ: a clang tree of only the libFuzzer targets of fuzz/ (docs/fuzzing.md; scripts/fuzz.sh configures it).
option(ADAS_FUZZ "Build only the libFuzzer targets of fuzz/ (needs clang)" OFF)
if(ADAS_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

if(ADAS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(fmi_master)
add_subdirectory(fip)
# FIP tool coupling, after the codec library (fip/, target adas_fip): the generic adapter FMU, the packager and
# the example tool. Guarded so that configuring never breaks while fip/ is being written.
add_subdirectory(fip/tools)
if(TARGET adas_fip)
  add_subdirectory(fip/adapter)
  add_subdirectory(fip/examples)
  add_subdirectory(fmi_master/replay)
endif()
# The tool folders join the build as they arrive; each needs only its own CMakeLists.txt (fip/ is added explicitly).
foreach(dir traffic sumo_nets vehicle_dyn vp ecu_apps driver)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(ADAS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ADAS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
