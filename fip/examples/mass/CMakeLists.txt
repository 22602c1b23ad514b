# The FIP example: a controlled point mass as a tool (fip-mass-tool → build/fmus/mass.fmu through the generic
# adapter) and the same arithmetic as an in-process FMU (mass_native), for the bit-for-bit comparison and the
# benchmark. Both without fused multiply-adds, so their last bits agree whatever the compiler flags.
add_executable(fip-mass-tool mass_tool.cpp)
target_link_libraries(fip-mass-tool PRIVATE adas_fip)
target_include_directories(fip-mass-tool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(fip-mass-tool PRIVATE -ffp-contract=off)

adas_add_tool_fmu(mass VARIABLES ${CMAKE_CURRENT_SOURCE_DIR}/mass.json TOOL fip-mass-tool)
# The same tool over TCP loopback and bundled into its .fmu (movable to another machine of this kind).
adas_add_tool_fmu(mass_tcp VARIABLES ${CMAKE_CURRENT_SOURCE_DIR}/mass.json TOOL fip-mass-tool TRANSPORT tcp)
adas_add_tool_fmu(mass_bundled VARIABLES ${CMAKE_CURRENT_SOURCE_DIR}/mass.json TOOL fip-mass-tool BUNDLE_TOOL)
# And loaded into the importer's process (docs/fip.md, "In-process tools"); mass.fmu stays a process for the
# tests of process behaviour.
adas_add_tool_module(fip-mass-fip SOURCES mass_tool.cpp LIBRARIES adas_fip)
target_include_directories(fip-mass-fip PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(fip-mass-fip PRIVATE -ffp-contract=off)
adas_add_tool_fmu(mass_inproc VARIABLES ${CMAKE_CURRENT_SOURCE_DIR}/mass.json TOOL fip-mass-tool IN_PROCESS fip-mass-fip)

adas_add_fmu(mass_native
  MODEL_DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/mass_native.xml.in
  SOURCES ${PROJECT_SOURCE_DIR}/tests/fmus/fmu_framework.c ${CMAKE_CURRENT_SOURCE_DIR}/mass_native.c
  LIBRARIES Threads::Threads m)
target_include_directories(fmu_mass_native PRIVATE ${PROJECT_SOURCE_DIR}/tests/fmus ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(fmu_mass_native PRIVATE -ffp-contract=off)
