# adas_vp: the SystemC/TLM virtual platform (vECUs around a libunicorn Cortex-A15). vp-run: its command line.

# --- libunicorn -------------------------------------------------------------------------------------------------
# Debian's libunicorn-dev 2.0.1 by default. A newer build (>= 2.1.2 has fast guest stores) is used when
# UNICORN_ROOT points to its prefix (include/unicorn/unicorn.h and lib/libunicorn.so), or through PKG_CONFIG_PATH.
set(UNICORN_ROOT "" CACHE PATH "Prefix of a libunicorn >= 2.0 to use instead of the system one, e.g. /opt/unicorn")
if(NOT "${UNICORN_ROOT}" STREQUAL "${ADAS_UNICORN_ROOT_USED}")
  # Another prefix than last time: search again instead of keeping the cached result.
  unset(ADAS_UNICORN_INCLUDE_DIR CACHE)
  unset(ADAS_UNICORN_LIBRARY CACHE)
  set(ADAS_UNICORN_ROOT_USED "${UNICORN_ROOT}" CACHE INTERNAL "UNICORN_ROOT of the cached libunicorn search")
endif()
if(UNICORN_ROOT)
  find_path(ADAS_UNICORN_INCLUDE_DIR unicorn/unicorn.h PATHS ${UNICORN_ROOT}/include NO_DEFAULT_PATH)
  find_library(ADAS_UNICORN_LIBRARY NAMES unicorn
               PATHS ${UNICORN_ROOT}/lib ${UNICORN_ROOT}/lib64 ${UNICORN_ROOT}/lib/${CMAKE_LIBRARY_ARCHITECTURE} ${UNICORN_ROOT}/build
               NO_DEFAULT_PATH)
  if(NOT ADAS_UNICORN_INCLUDE_DIR OR NOT ADAS_UNICORN_LIBRARY)
    message(FATAL_ERROR "UNICORN_ROOT=${UNICORN_ROOT}: need include/unicorn/unicorn.h and lib/libunicorn.so there")
  endif()
else()
  pkg_check_modules(PC_UNICORN QUIET unicorn>=2.0)
  find_path(ADAS_UNICORN_INCLUDE_DIR unicorn/unicorn.h HINTS ${PC_UNICORN_INCLUDE_DIRS})
  find_library(ADAS_UNICORN_LIBRARY NAMES unicorn HINTS ${PC_UNICORN_LIBRARY_DIRS})
  if(NOT ADAS_UNICORN_INCLUDE_DIR OR NOT ADAS_UNICORN_LIBRARY)
    message(FATAL_ERROR "libunicorn >= 2.0 not found: install libunicorn-dev (scripts/setup.sh) or set -DUNICORN_ROOT=PREFIX")
  endif()
endif()
file(STRINGS ${ADAS_UNICORN_INCLUDE_DIR}/unicorn/unicorn.h _uc_version REGEX "#define UC_API_(MAJOR|MINOR|PATCH) ")
string(REGEX REPLACE ".*MAJOR ([0-9]+).*MINOR ([0-9]+).*PATCH ([0-9]+).*" "\\1.\\2.\\3" ADAS_UNICORN_VERSION "${_uc_version}")
message(STATUS "vp: libunicorn ${ADAS_UNICORN_VERSION}: ${ADAS_UNICORN_LIBRARY}")
if(ADAS_UNICORN_VERSION VERSION_LESS 2.0)
  message(FATAL_ERROR "vp: libunicorn ${ADAS_UNICORN_VERSION} is too old (need >= 2.0 for uc_ctl and the Cortex-A15 model)")
endif()
add_library(adas_unicorn INTERFACE)
target_include_directories(adas_unicorn SYSTEM INTERFACE ${ADAS_UNICORN_INCLUDE_DIR})
target_link_libraries(adas_unicorn INTERFACE ${ADAS_UNICORN_LIBRARY})

# --- SystemC 2.3 (pkg-config) -------------------------------------------------------------------------------------
pkg_check_modules(SYSTEMC REQUIRED IMPORTED_TARGET systemc>=2.3)
# Debian's libsystemc was built as C++17; its headers pick an ABI-check symbol from __cplusplus, so say 17 here.
add_library(adas_systemc INTERFACE)
target_link_libraries(adas_systemc INTERFACE PkgConfig::SYSTEMC)
target_compile_definitions(adas_systemc INTERFACE SC_CPLUSPLUS=201703L)
target_sources(adas_systemc INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src/sc_main_stub.cpp)

add_library(adas_vp STATIC
  src/arm_insn.cpp
  src/cpu.cpp
  src/can_bus.cpp
  src/can_controller.cpp
  src/dbc.cpp
  src/elf_loader.cpp
  src/event_queue.cpp
  src/gdb_server.cpp
  src/kernel.cpp
  src/memory.cpp
  src/peripheral.cpp
  src/platform.cpp
  src/platform_config.cpp
  src/quantum_keeper.cpp
  src/register_bank.cpp
  src/residual_bus.cpp
  src/router.cpp
  src/sync_strategy.cpp
  src/sysctrl.cpp
  src/timer_sp804.cpp
  src/uart_pl011.cpp
  src/vecu.cpp
  src/vecu_context.cpp
  src/vic_pl190.cpp)
target_include_directories(adas_vp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adas_vp PUBLIC adas_core adas_systemc Threads::Threads PRIVATE adas_unicorn nlohmann_json::nlohmann_json)
set_target_properties(adas_vp PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(vp-run cli/vp_run.cpp)
target_link_libraries(vp-run PRIVATE adas_vp CLI11::CLI11 nlohmann_json::nlohmann_json)

# adas-vp-tool and build/fmus/vp.fmu (docs/vp-residual-bus.md): the FMU's variables are the signals of adas.dbc,
# listed by the tool itself (--variables) at build time, so the variable list cannot drift from the DBC.
if(TARGET adas_fip)
  set(ADAS_VP_DBC ${PROJECT_SOURCE_DIR}/ecu_apps/dbc/adas.dbc)
  add_executable(adas-vp-tool tool/vp_tool.cpp)
  target_link_libraries(adas-vp-tool PRIVATE adas_vp adas_fip CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(adas-vp-tool PRIVATE ADAS_DEFAULT_DBC="${ADAS_VP_DBC}")
  if(TARGET fip_adapter AND TARGET fip-package)
    set(vp_list ${CMAKE_CURRENT_BINARY_DIR}/vp.json)
    add_custom_command(OUTPUT ${vp_list}
      COMMAND adas-vp-tool --variables ${ADAS_VP_DBC} -o ${vp_list}
      DEPENDS adas-vp-tool ${ADAS_VP_DBC}
      COMMENT "Listing the FMI variables of vp.fmu from adas.dbc" VERBATIM)
    adas_add_tool_fmu(vp VARIABLES ${vp_list} TOOL adas-vp-tool ARGS --dbc \${FMU_RESOURCES}/adas.dbc
      RESOURCES ${ADAS_VP_DBC})
  endif()
endif()
