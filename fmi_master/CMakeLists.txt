# adas_core: errors, time. adas_fmi: FMU import. adas_ssp: SSP loader. adas_master: the co-simulation master.
add_library(adas_core STATIC src/error.cpp src/time.cpp)
target_include_directories(adas_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(adas_fmi STATIC
  src/model_description.cpp
  src/fmu_package.cpp
  src/fmu_library.cpp
  src/fmu_instance.cpp)
target_link_libraries(adas_fmi PUBLIC adas_core PRIVATE pugixml::pugixml PkgConfig::LIBZIP ${CMAKE_DL_LIBS} Threads::Threads)

add_library(adas_ssp STATIC src/system_structure.cpp)
target_link_libraries(adas_ssp PUBLIC adas_core PRIVATE pugixml::pugixml)

add_library(adas_master STATIC
  src/step_thread.cpp
  src/system.cpp
  src/run.cpp
  src/execution.cpp
  src/algorithm.cpp
  src/csv_recorder.cpp
  src/run_summary.cpp
  src/realtime_pacer.cpp
  src/drive_component.cpp)
target_link_libraries(adas_master PUBLIC adas_fmi adas_ssp Threads::Threads PRIVATE nlohmann_json::nlohmann_json)

# adas_live: the browser live view (civetweb HTTP + WebSocket server, the frame observer, the road map); docs/live.md.
add_library(adas_live STATIC src/allowed_hosts.cpp src/live_server.cpp src/live_view.cpp src/road_map.cpp)
target_link_libraries(adas_live PUBLIC adas_master civetweb::civetweb PRIVATE pugixml::pugixml nlohmann_json::nlohmann_json)

add_executable(adas-cosim cli/main.cpp cli/sweep.cpp cli/child_process.cpp cli/job_runner.cpp cli/report.cpp cli/live.cpp
  cli/temp_root.cpp cli/scenario.cpp cli/test_command.cpp cli/resim.cpp)
# adas_road_network and adas_sumo_config read .net.xml and .sumocfg files without ODE or SUMO (the scenario command).
target_link_libraries(adas-cosim PRIVATE adas_master adas_live adas_road_network adas_sumo_config CLI11::CLI11
  nlohmann_json::nlohmann_json pugixml::pugixml)
adas_use_allocator(adas-cosim)
target_compile_definitions(adas-cosim PRIVATE ADAS_SUMO_NETS_DIR="${PROJECT_BINARY_DIR}/sumo_nets"
  ADAS_SCENARIO_TEMPLATE_DIR="${PROJECT_SOURCE_DIR}/scenarios" ADAS_SC_DIR="${PROJECT_SOURCE_DIR}/ecu_apps/sc"
  ADAS_DEFAULT_FMU_DIR="${ADAS_FMU_DIR}" ADAS_CATALOGUE_DIR="${PROJECT_SOURCE_DIR}/scenarios/catalogue")
# The live view's page: build/share/adas-cosim/live links to fmi_master/live/www (an edited page counts at once).
set(live_link ${PROJECT_BINARY_DIR}/share/adas-cosim/live)
add_custom_command(OUTPUT ${live_link}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/adas-cosim
  COMMAND ${CMAKE_COMMAND} -E create_symlink ${CMAKE_CURRENT_SOURCE_DIR}/live/www ${live_link}
  COMMENT "share/adas-cosim/live")
add_custom_target(adas_live_assets DEPENDS ${live_link})
add_dependencies(adas-cosim adas_live_assets)
install(DIRECTORY live/www/ DESTINATION share/adas-cosim/live)
# `adas-cosim report` runs scripts/report.py (and the scripts it imports) from <bin>/../share/adas-cosim/ first, the
# source tree second. In the build tree they are symbolic links to scripts/, so an edited script counts at once;
# `cmake --install` copies them next to the installed binary.
target_compile_definitions(adas-cosim PRIVATE ADAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ADAS_VERSION="${PROJECT_VERSION}")
set(report_scripts)
foreach(script report.py plot_results.py task_trace.py drive_metrics.py adas_metrics.py verdict_plots.py)
  set(link ${PROJECT_BINARY_DIR}/share/adas-cosim/${script})
  add_custom_command(OUTPUT ${link}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/adas-cosim
    COMMAND ${CMAKE_COMMAND} -E create_symlink ${PROJECT_SOURCE_DIR}/scripts/${script} ${link}
    DEPENDS ${PROJECT_SOURCE_DIR}/scripts/${script}
    COMMENT "share/adas-cosim/${script}")
  list(APPEND report_scripts ${link})
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/${script} DESTINATION share/adas-cosim)
endforeach()
add_custom_target(adas_report_scripts DEPENDS ${report_scripts})
add_dependencies(adas-cosim adas_report_scripts)
install(TARGETS adas-cosim RUNTIME DESTINATION bin)
