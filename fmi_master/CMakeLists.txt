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
  src/thread_pool.cpp
  src/system.cpp
  src/run.cpp
  src/execution.cpp
  src/algorithm.cpp
  src/csv_recorder.cpp
  src/run_summary.cpp
  src/realtime_pacer.cpp
  src/drive_component.cpp)
target_link_libraries(adas_master PUBLIC adas_fmi adas_ssp Threads::Threads PRIVATE nlohmann_json::nlohmann_json)

add_executable(adas-cosim cli/main.cpp cli/sweep.cpp cli/child_process.cpp)
target_link_libraries(adas-cosim PRIVATE adas_master CLI11::CLI11 nlohmann_json::nlohmann_json)
