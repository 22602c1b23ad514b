# The generic FIP adapter FMU (docs/fip.md): one shared library, copied unchanged into every tool FMU by
# adas_add_tool_fmu (cmake/fip_fmu.cmake). fip_adapter_core holds everything but the C API so tests can use it.
add_library(fip_adapter_core STATIC tool_config.cpp tool_process.cpp step_collector.cpp tool_gate.cpp tool_link.cpp
  tool_coupling.cpp
  adapter_instance.cpp)
target_include_directories(fip_adapter_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/fmi_master/include)
target_link_libraries(fip_adapter_core PUBLIC adas_fip nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})
set_target_properties(fip_adapter_core PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_library(fip_adapter MODULE adapter.cpp)
target_link_libraries(fip_adapter PRIVATE fip_adapter_core)
target_compile_definitions(fip_adapter PRIVATE ADAS_FMI2_DECLARE_FUNCTIONS)
set_target_properties(fip_adapter PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Only fmi2* leave the library (the version script), and it must resolve completely when it is dlopen'ed.
target_link_options(fip_adapter PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/fmi2_exports.map
  -Wl,--no-undefined -Wl,--exclude-libs,ALL)
set_property(TARGET fip_adapter APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fmi2_exports.map)
