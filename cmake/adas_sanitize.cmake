# Sanitizer builds of the host code (docs/sanitizers.md). ADAS_SANITIZE names the sanitizers, as a CMake list:
#
#   -DADAS_SANITIZE="address;undefined"   ASan + UBSan (every UBSan report is an error: -fno-sanitize-recover)
#   -DADAS_SANITIZE=thread                TSan
#
# The flags go to every host C/C++ compile and link, so the executables, the FMU shared objects they dlopen and the
# tool processes they start all carry the same runtime (no LD_PRELOAD needed). The ARM firmware is compiled by
# custom commands with arm-none-eabi-gcc (cmake/adas_firmware.cmake) and never sees these flags.
# scripts/sanitize.sh configures build-asan/ and build-tsan/ with this option and sets the runtime options.

set(ADAS_SANITIZE "" CACHE STRING "Sanitizers for the host code: \"address;undefined\" or \"thread\" (empty: none)")

if(ADAS_SANITIZE)
  foreach(s ${ADAS_SANITIZE})
    if(NOT s MATCHES "^(address|undefined|thread)$")
      message(FATAL_ERROR "ADAS_SANITIZE: unknown sanitizer '${s}'; use \"address;undefined\" or \"thread\"")
    endif()
  endforeach()
  if("thread" IN_LIST ADAS_SANITIZE AND "address" IN_LIST ADAS_SANITIZE)
    message(FATAL_ERROR "ADAS_SANITIZE: thread and address cannot be combined; configure two build directories")
  endif()
  list(JOIN ADAS_SANITIZE "," adas_sanitize_joined)
  set(adas_sanitize_flags -fsanitize=${adas_sanitize_joined} -fno-omit-frame-pointer)
  if("undefined" IN_LIST ADAS_SANITIZE)
    list(APPEND adas_sanitize_flags -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${adas_sanitize_flags})
  add_link_options(${adas_sanitize_flags})
  # Lets tests skip what cannot run under a sanitizer (e.g. timing-bound checks), saying why.
  if("address" IN_LIST ADAS_SANITIZE)
    add_compile_definitions(ADAS_SANITIZE_ADDRESS=1)
  endif()
  if("thread" IN_LIST ADAS_SANITIZE)
    add_compile_definitions(ADAS_SANITIZE_THREAD=1)
  endif()
  message(STATUS "Sanitizers: ${adas_sanitize_flags}")
endif()
