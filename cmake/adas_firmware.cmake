# ARM firmware for the vECUs, built inside the host build with arm-none-eabi-gcc (a second toolchain driven by
# custom commands: no separate CMake project, dependencies tracked through depfiles).
#
#   adas_add_firmware_library(name SOURCES ... [INCLUDES dir...] [DEFINES D=1...])
#       → build/firmware/lib<name>.a, target fw_<name>
#   adas_add_firmware(name SOURCES ... [LIBRARIES lib...] [INCLUDES ...] [DEFINES ...] [OPTIONS cflag...]
#                     [LINKER_SCRIPT file] [LINK_OPTIONS ...])
#       → build/firmware/<name>.elf (+ .map, .lst), target fw_<name>; the ELF path is in the target property ELF
#
# All firmware targets are collected in the global property ADAS_FIRMWARE (tests depend on them).
# Code is ARM state (-marm) for a Cortex-A15 with VFPv4/NEON and the hard-float ABI; newlib comes from the
# toolchain's matching multilib.

find_program(ARM_GCC arm-none-eabi-gcc REQUIRED)
find_program(ARM_AR arm-none-eabi-ar REQUIRED)
find_program(ARM_OBJDUMP arm-none-eabi-objdump)

set(ADAS_FIRMWARE_DIR ${PROJECT_BINARY_DIR}/firmware CACHE INTERNAL "where firmware ELFs are written")
set(ADAS_FW_CPU_FLAGS -mcpu=cortex-a15 -marm -mfpu=neon-vfpv4 -mfloat-abi=hard)
set(ADAS_FW_CFLAGS ${ADAS_FW_CPU_FLAGS} -O2 -g -ffunction-sections -fdata-sections -Wall -Wextra -fno-common)

# Compiles SOURCES into objects under build/firmware/obj/<name>/ and returns their paths in <out_var>.
function(_adas_fw_compile name out_var)
  cmake_parse_arguments(FW "" "" "SOURCES;INCLUDES;DEFINES;OPTIONS" ${ARGN})
  set(flags ${ADAS_FW_CFLAGS} ${FW_OPTIONS})
  foreach(inc ${FW_INCLUDES})
    get_filename_component(inc ${inc} ABSOLUTE)
    list(APPEND flags -I${inc})
  endforeach()
  foreach(def ${FW_DEFINES})
    list(APPEND flags -D${def})
  endforeach()
  set(objs)
  foreach(src ${FW_SOURCES})
    get_filename_component(abs ${src} ABSOLUTE)
    get_filename_component(base ${src} NAME)
    set(obj ${ADAS_FIRMWARE_DIR}/obj/${name}/${base}.o)
    set(std)
    if(base MATCHES "\\.c$")
      set(std -std=gnu11)
    endif()
    add_custom_command(
      OUTPUT ${obj}
      COMMAND ${ARM_GCC} ${flags} ${std} -MD -MF ${obj}.d -c ${abs} -o ${obj}
      DEPENDS ${abs}
      DEPFILE ${obj}.d
      COMMENT "ARM CC ${name}/${base}"
      VERBATIM)
    list(APPEND objs ${obj})
  endforeach()
  set(${out_var} ${objs} PARENT_SCOPE)
endfunction()

function(adas_add_firmware_library name)
  cmake_parse_arguments(FW "" "" "SOURCES;INCLUDES;DEFINES" ${ARGN})
  _adas_fw_compile(${name} objs SOURCES ${FW_SOURCES} INCLUDES ${FW_INCLUDES} DEFINES ${FW_DEFINES})
  set(lib ${ADAS_FIRMWARE_DIR}/lib${name}.a)
  add_custom_command(
    OUTPUT ${lib}
    COMMAND ${CMAKE_COMMAND} -E rm -f ${lib}
    COMMAND ${ARM_AR} rcs ${lib} ${objs}
    DEPENDS ${objs}
    COMMENT "ARM AR lib${name}.a"
    VERBATIM)
  add_custom_target(fw_${name} ALL DEPENDS ${lib})
  set_target_properties(fw_${name} PROPERTIES ARCHIVE ${lib})
endfunction()

function(adas_add_firmware name)
  cmake_parse_arguments(FW "" "LINKER_SCRIPT" "SOURCES;LIBRARIES;INCLUDES;DEFINES;OPTIONS;LINK_OPTIONS" ${ARGN})
  set(includes ${FW_INCLUDES})
  set(archives)
  set(lib_targets)
  foreach(l ${FW_LIBRARIES})
    list(APPEND archives ${ADAS_FIRMWARE_DIR}/lib${l}.a)
    list(APPEND lib_targets fw_${l})
    get_property(lib_inc GLOBAL PROPERTY ADAS_FW_INCLUDES_${l})
    list(APPEND includes ${lib_inc})
  endforeach()
  _adas_fw_compile(${name} objs SOURCES ${FW_SOURCES} INCLUDES ${includes} DEFINES ${FW_DEFINES} OPTIONS ${FW_OPTIONS})
  set(script ${FW_LINKER_SCRIPT})
  if(NOT script)
    get_property(script GLOBAL PROPERTY ADAS_FW_DEFAULT_LINKER_SCRIPT)
  endif()
  get_filename_component(script ${script} ABSOLUTE)
  set(elf ${ADAS_FIRMWARE_DIR}/${name}.elf)
  set(lst_cmd)
  if(ARM_OBJDUMP)
    set(lst_cmd COMMAND sh -c "${ARM_OBJDUMP} -d -S ${elf} > ${ADAS_FIRMWARE_DIR}/${name}.lst")
  endif()
  # Our startup code replaces crt0 (-nostartfiles); the BSP archive is linked twice around libc so that
  # newlib's references to the syscalls resolve to it.
  add_custom_command(
    OUTPUT ${elf}
    COMMAND ${ARM_GCC} ${ADAS_FW_CPU_FLAGS} -nostartfiles -T ${script} -Wl,--gc-sections -Wl,-Map=${ADAS_FIRMWARE_DIR}/${name}.map
            ${FW_LINK_OPTIONS} ${objs} -Wl,--start-group ${archives} -lc -lm -lgcc -Wl,--end-group -o ${elf}
    ${lst_cmd}
    DEPENDS ${objs} ${archives} ${script}
    COMMENT "ARM LD ${name}.elf"
    VERBATIM)
  add_custom_target(fw_${name} ALL DEPENDS ${elf})
  if(lib_targets)
    add_dependencies(fw_${name} ${lib_targets})
  endif()
  set_target_properties(fw_${name} PROPERTIES ELF ${elf})
  set_property(GLOBAL APPEND PROPERTY ADAS_FIRMWARE fw_${name})
endfunction()
