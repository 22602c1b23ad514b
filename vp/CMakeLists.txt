# adas_vp: the SystemC/TLM virtual platform (vECUs around a libunicorn Cortex-A15). vp-run: its command line.

# --- libunicorn -------------------------------------------------------------------------------------------------
# libunicorn 2.1 from the project-local prefix .deps/unicorn by default: scripts/fetch_unicorn.sh (run by
# scripts/setup.sh) unpacks Debian trixie's binary packages there. bookworm's 2.0.1 takes a slow path on every guest
# store (docs/vp.md "libunicorn"). Without that prefix the system's libunicorn-dev is used, with a warning.
# UNICORN_ROOT names another prefix (include/unicorn/unicorn.h, lib/libunicorn.so); UNICORN_ROOT=system forces the
# system's. Binaries find the prefix's shared library through their RUNPATH.
set(ADAS_LOCAL_UNICORN "${PROJECT_SOURCE_DIR}/.deps/unicorn")
set(UNICORN_ROOT "" CACHE STRING "Prefix of the libunicorn >= 2.0 to use; empty: ${ADAS_LOCAL_UNICORN} when there, else the system's; 'system': the system's")
set(_uc_root "${UNICORN_ROOT}")
if(_uc_root STREQUAL "" AND EXISTS "${ADAS_LOCAL_UNICORN}/include/unicorn/unicorn.h")
  set(_uc_root "${ADAS_LOCAL_UNICORN}")
endif()
if(_uc_root STREQUAL "system")
  set(_uc_root "")
endif()
if(NOT "${_uc_root}" STREQUAL "${ADAS_UNICORN_ROOT_USED}")
  # Another prefix than last time: search again instead of keeping the cached result.
  unset(ADAS_UNICORN_INCLUDE_DIR CACHE)
  unset(ADAS_UNICORN_LIBRARY CACHE)
  set(ADAS_UNICORN_ROOT_USED "${_uc_root}" CACHE INTERNAL "the prefix of the cached libunicorn search")
endif()
if(_uc_root)
  find_path(ADAS_UNICORN_INCLUDE_DIR unicorn/unicorn.h PATHS ${_uc_root}/include NO_DEFAULT_PATH)
  find_library(ADAS_UNICORN_LIBRARY NAMES unicorn
               PATHS ${_uc_root}/lib ${_uc_root}/lib64 ${_uc_root}/lib/${CMAKE_LIBRARY_ARCHITECTURE} ${_uc_root}/build
               NO_DEFAULT_PATH)
  if(NOT ADAS_UNICORN_INCLUDE_DIR OR NOT ADAS_UNICORN_LIBRARY)
    message(FATAL_ERROR "libunicorn prefix ${_uc_root}: need include/unicorn/unicorn.h and lib/libunicorn.so there")
  endif()
else()
  pkg_check_modules(PC_UNICORN QUIET unicorn>=2.0)
  find_path(ADAS_UNICORN_INCLUDE_DIR unicorn/unicorn.h HINTS ${PC_UNICORN_INCLUDE_DIRS})
  find_library(ADAS_UNICORN_LIBRARY NAMES unicorn HINTS ${PC_UNICORN_LIBRARY_DIRS})
  if(NOT ADAS_UNICORN_INCLUDE_DIR OR NOT ADAS_UNICORN_LIBRARY)
    message(FATAL_ERROR "libunicorn >= 2.0 not found: run scripts/setup.sh (installs libunicorn-dev, fetches 2.1 into .deps/unicorn) or set -DUNICORN_ROOT=PREFIX")
  endif()
endif()
file(STRINGS ${ADAS_UNICORN_INCLUDE_DIR}/unicorn/unicorn.h _uc_version REGEX "#define UC_API_(MAJOR|MINOR|PATCH) ")
string(REGEX REPLACE ".*MAJOR ([0-9]+).*MINOR ([0-9]+).*PATCH ([0-9]+).*" "\\1.\\2.\\3" ADAS_UNICORN_VERSION "${_uc_version}")
message(STATUS "vp: libunicorn ${ADAS_UNICORN_VERSION}: ${ADAS_UNICORN_LIBRARY}")
if(ADAS_UNICORN_VERSION VERSION_LESS 2.1 AND NOT UNICORN_ROOT STREQUAL "system")
  message(WARNING "vp: using libunicorn ${ADAS_UNICORN_VERSION} (${ADAS_UNICORN_LIBRARY}): guest stores run about "
                  "30x slower than with 2.1 and every vECU reserves 1 GiB of address space. Run "
                  "scripts/fetch_unicorn.sh to put 2.1 into ${ADAS_LOCAL_UNICORN}, then configure again "
                  "(-DUNICORN_ROOT=system silences this).")
endif()
if(ADAS_UNICORN_VERSION VERSION_LESS 2.0)
  message(FATAL_ERROR "vp: libunicorn ${ADAS_UNICORN_VERSION} is too old (need >= 2.0 for uc_ctl and the Cortex-A15 model)")
endif()
# adas-cosim --version names the libunicorn its tools were built with (fmi_master is configured before vp).
if(TARGET adas-cosim)
  target_compile_definitions(adas-cosim PRIVATE "ADAS_UNICORN_BUILD=\"${ADAS_UNICORN_VERSION}, ${ADAS_UNICORN_LIBRARY}\"")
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
  src/calibration.cpp
  src/cpu.cpp
  src/can_bus.cpp
  src/can_controller.cpp
  src/can_log.cpp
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
  adas_add_tool_module(adas-vp-fip SOURCES tool/vp_tool.cpp
    LIBRARIES adas_vp adas_fip CLI11::CLI11 nlohmann_json::nlohmann_json DEFINITIONS ADAS_DEFAULT_DBC="${ADAS_VP_DBC}")
  if(TARGET fip_adapter AND TARGET fip-package)
    set(vp_list ${CMAKE_CURRENT_BINARY_DIR}/vp.json)
    add_custom_command(OUTPUT ${vp_list}
      COMMAND adas-vp-tool --variables ${ADAS_VP_DBC} -o ${vp_list}
      DEPENDS adas-vp-tool ${ADAS_VP_DBC}
      COMMENT "Listing the FMI variables of vp.fmu from adas.dbc" VERBATIM)
    adas_add_tool_fmu(vp VARIABLES ${vp_list} TOOL adas-vp-tool IN_PROCESS adas-vp-fip ARGS --dbc \${FMU_RESOURCES}/adas.dbc
      RESOURCES ${ADAS_VP_DBC})
  endif()
endif()
