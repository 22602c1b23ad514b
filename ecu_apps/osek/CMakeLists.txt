# OSEK/VDX OS for the vECUs (docs/osek.md): the host tool oil-gen (library adas_oil), the kernel as a firmware
# library, adas_add_osek_firmware() for applications, the test firmware and the examples.
add_library(adas_oil STATIC tools/oil_gen/src/oil_parser.cpp tools/oil_gen/src/oil_validate.cpp
                            tools/oil_gen/src/oil_generate.cpp)
target_include_directories(adas_oil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools/oil_gen/include)
target_link_libraries(adas_oil PUBLIC adas_core PRIVATE nlohmann_json::nlohmann_json)

add_executable(oil-gen tools/oil_gen/oil_gen_main.cpp)
target_link_libraries(oil-gen PRIVATE adas_oil CLI11::CLI11)

set(OSEK_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "the OSEK sources: adas_add_osek_firmware() is called from other folders")
adas_add_firmware_library(osek
  SOURCES src/os_kernel.c src/os_switch.S
  INCLUDES include ${BSP_DIR}/include
  DEFINES OSEK_KERNEL)

# adas_add_osek_firmware(name OIL file.oil SOURCES ... [LIBRARIES ...] [DEFINES ...] [OPTIONS ...])
#   runs oil-gen on the OIL file (→ build/firmware/osek/<name>/os_cfg.{h,c}, os_cfg-names.json), compiles the
#   generated tables with the application and links the firmware LIBRARIES (e.g. adas_apps), the kernel and the
#   BSP → build/firmware/<name>.elf.
#   The names JSON path is in the target property OSEK_NAMES.
function(adas_add_osek_firmware name)
  cmake_parse_arguments(OS "" "OIL" "SOURCES;LIBRARIES;DEFINES;OPTIONS" ${ARGN})
  get_filename_component(oil ${OS_OIL} ABSOLUTE)
  set(gen ${ADAS_FIRMWARE_DIR}/osek/${name})
  add_custom_command(
    OUTPUT ${gen}/os_cfg.h ${gen}/os_cfg.c ${gen}/os_cfg-names.json
    COMMAND oil-gen ${oil} --out-dir ${gen}
    DEPENDS oil-gen ${oil}
    COMMENT "OIL ${name}"
    VERBATIM)
  set(srcs)
  foreach(s ${OS_SOURCES})
    get_filename_component(abs ${s} ABSOLUTE)
    list(APPEND srcs ${abs})
  endforeach()
  set_source_files_properties(${gen}/os_cfg.c PROPERTIES GENERATED TRUE)
  adas_add_firmware(${name} SOURCES ${srcs} ${gen}/os_cfg.c LIBRARIES ${OS_LIBRARIES} osek bsp
    INCLUDES ${OSEK_DIR}/include ${gen} DEFINES ${OS_DEFINES} OPTIONS ${OS_OPTIONS})
  foreach(abs ${srcs})
    get_filename_component(base ${abs} NAME)
    add_custom_command(OUTPUT ${ADAS_FIRMWARE_DIR}/obj/${name}/${base}.o APPEND DEPENDS ${gen}/os_cfg.h)
  endforeach()
  # The generated header must exist before an application source is compiled (the object's custom command
  # made by adas_add_firmware gets it as a dependency).
  set_target_properties(fw_${name} PROPERTIES OSEK_NAMES ${gen}/os_cfg-names.json)
endfunction()

add_subdirectory(tests)
add_subdirectory(examples)
