# fuzz/: libFuzzer targets for every parser of outside input (docs/fuzzing.md). Only configured with -DADAS_FUZZ=ON
# and clang (scripts/fuzz.sh does both, into build/fuzz): the top-level CMakeLists.txt then adds this folder and
# nothing else. Each target compiles the parser's own sources with -fsanitize=fuzzer-no-link,address,undefined, so
# only the code that reads the input and the libraries it needs are built.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ADAS_FUZZ needs clang (libFuzzer): configure with -DCMAKE_C_COMPILER=clang "
                      "-DCMAKE_CXX_COMPILER=clang++, or run scripts/fuzz.sh")
endif()

set(ADAS_FUZZ_SANITIZERS "address,undefined" CACHE STRING "sanitizers the fuzz targets are built with")
set(fuzz_flags -fsanitize=fuzzer-no-link,${ADAS_FUZZ_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer)
set(src ${PROJECT_SOURCE_DIR})

# The common part of every parser: adas::error and the time helpers.
add_library(fuzz_core STATIC ${src}/fmi_master/src/error.cpp ${src}/fmi_master/src/time.cpp)
target_include_directories(fuzz_core PUBLIC ${src}/fmi_master/include ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(fuzz_core PUBLIC ${fuzz_flags})
target_link_options(fuzz_core PUBLIC -fsanitize=fuzzer,${ADAS_FUZZ_SANITIZERS})

set(ADAS_FUZZ_TARGETS "" CACHE INTERNAL "")
# adas_fuzz_target(name SOURCES parser sources... [INCLUDES dirs...] [LIBRARIES libs...])
#   → bin/fuzz_<name> from fuzz_<name>.cpp; its seeds are fuzz/corpus/<name>/, its dictionary fuzz/dict/<name>.dict.
function(adas_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;INCLUDES;LIBRARIES" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp ${F_SOURCES})
  target_include_directories(fuzz_${name} PRIVATE ${F_INCLUDES})
  target_link_libraries(fuzz_${name} PRIVATE fuzz_core ${F_LIBRARIES})
  set(ADAS_FUZZ_TARGETS ${ADAS_FUZZ_TARGETS} ${name} CACHE INTERNAL "")
endfunction()

set(fip_sources ${src}/fip/src/frame.cpp ${src}/fip/src/values.cpp ${src}/fip/src/protocol.cpp)
adas_fuzz_target(fip_frame SOURCES ${fip_sources} INCLUDES ${src}/fip/include)
adas_fuzz_target(fip_message SOURCES ${fip_sources} INCLUDES ${src}/fip/include)
adas_fuzz_target(fip_json SOURCES ${src}/fip/adapter/tool_config.cpp ${fip_sources}
  INCLUDES ${src}/fip/include ${src}/fip/adapter LIBRARIES nlohmann_json::nlohmann_json)
adas_fuzz_target(model_description SOURCES ${src}/fmi_master/src/model_description.cpp LIBRARIES pugixml::pugixml)
adas_fuzz_target(ssd SOURCES ${src}/fmi_master/src/system_structure.cpp LIBRARIES pugixml::pugixml)
adas_fuzz_target(ssv SOURCES ${src}/fmi_master/src/system_structure.cpp LIBRARIES pugixml::pugixml)
adas_fuzz_target(dbc SOURCES ${src}/vp/src/dbc.cpp INCLUDES ${src}/vp/include)
adas_fuzz_target(elf SOURCES ${src}/vp/src/elf_loader.cpp INCLUDES ${src}/vp/include)
# platform_config.h includes the vECU's headers (SystemC); the parser itself calls no SystemC code.
pkg_check_modules(SYSTEMC REQUIRED IMPORTED_TARGET systemc>=2.3)
adas_fuzz_target(platform_json SOURCES ${src}/vp/src/platform_config.cpp ${src}/vp/src/calibration.cpp ${src}/vp/src/elf_loader.cpp ${src}/vp/src/sc_main_stub.cpp
  sync_strategy_names.cpp
  INCLUDES ${src}/vp/include LIBRARIES PkgConfig::SYSTEMC nlohmann_json::nlohmann_json)
target_compile_definitions(fuzz_platform_json PRIVATE SC_CPLUSPLUS=201703L)
adas_fuzz_target(vehicle_json SOURCES ${src}/vehicle_dyn/src/vehicle_spec.cpp INCLUDES ${src}/vehicle_dyn/include
  LIBRARIES nlohmann_json::nlohmann_json)
target_compile_definitions(fuzz_vehicle_json PRIVATE ADAS_VEHICLE_PRESET_DIR="" ADAS_VEHICLE_SOURCE_PRESET_DIR=""
  ADAS_SUMO_NET_DIR="")
adas_fuzz_target(oil SOURCES ${src}/ecu_apps/osek/tools/oil_gen/src/oil_parser.cpp
  ${src}/ecu_apps/osek/tools/oil_gen/src/oil_validate.cpp ${src}/ecu_apps/osek/tools/oil_gen/src/oil_generate.cpp
  INCLUDES ${src}/ecu_apps/osek/tools/oil_gen/include LIBRARIES nlohmann_json::nlohmann_json)
adas_fuzz_target(drive_log SOURCES ${src}/driver/src/drive_log.cpp INCLUDES ${src}/driver/include)
adas_fuzz_target(manoeuvre SOURCES ${src}/driver/src/manoeuvre.cpp INCLUDES ${src}/driver/include)

# The list scripts/fuzz.sh runs by default.
file(WRITE ${PROJECT_BINARY_DIR}/fuzz_targets.txt "")
foreach(t IN LISTS ADAS_FUZZ_TARGETS)
  file(APPEND ${PROJECT_BINARY_DIR}/fuzz_targets.txt "${t}\n")
endforeach()
add_custom_target(fuzz_all)
foreach(t IN LISTS ADAS_FUZZ_TARGETS)
  add_dependencies(fuzz_all fuzz_${t})
endforeach()
