# Re-simulation of recorded data (docs/resim.md): adas-replay-tool plays back a run's recorded ADAS inputs as
# build/fmus/replay.fmu; adas-cosim resim wires it to an ADAS component and compares the outputs.
add_executable(adas-replay-tool replay_tool.cpp)
target_link_libraries(adas-replay-tool PRIVATE adas_fip)
adas_add_tool_module(adas-replay-fip SOURCES replay_tool.cpp LIBRARIES adas_fip)
adas_add_tool_fmu(replay VARIABLES ${CMAKE_CURRENT_SOURCE_DIR}/replay.json TOOL adas-replay-tool
  IN_PROCESS adas-replay-fip)
