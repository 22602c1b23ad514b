# The heap allocator of the processes that host the simulators (docs/master.md, "Memory allocator").
#   -DADAS_ALLOCATOR=jemalloc (default)  link jemalloc (Debian's libjemalloc-dev): SUMO allocates and frees on every
#                                        step, and with glibc's malloc that costs ≈ 12 % of a city step
#   -DADAS_ALLOCATOR=system              glibc's malloc
# Sanitizer builds always use the system allocator (ASan and TSan replace malloc themselves).
set(ADAS_ALLOCATOR "jemalloc" CACHE STRING "Heap allocator of adas-cosim and the tool executables: jemalloc or system")
set_property(CACHE ADAS_ALLOCATOR PROPERTY STRINGS jemalloc system)
if(NOT ADAS_ALLOCATOR MATCHES "^(jemalloc|system)$")
  message(FATAL_ERROR "ADAS_ALLOCATOR=${ADAS_ALLOCATOR}: use jemalloc or system")
endif()
set(ADAS_ALLOCATOR_IN_USE system)
if(ADAS_ALLOCATOR STREQUAL "jemalloc" AND NOT ADAS_SANITIZE)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(JEMALLOC QUIET IMPORTED_TARGET jemalloc)
  endif()
  if(JEMALLOC_FOUND)
    set(ADAS_ALLOCATOR_IN_USE jemalloc)
  else()
    message(WARNING "jemalloc not found (apt-get install libjemalloc-dev; scripts/setup.sh does): adas-cosim uses "
                    "glibc's malloc, and a city co-simulation steps ≈ 12 % slower")
  endif()
endif()
message(STATUS "Heap allocator of adas-cosim and the tools: ${ADAS_ALLOCATOR_IN_USE}")

# adas_use_allocator(<executable>): link the chosen allocator (it then serves every library of the process,
# the in-process tools' included).
function(adas_use_allocator target)
  if(ADAS_ALLOCATOR_IN_USE STREQUAL "jemalloc")
    target_link_libraries(${target} PRIVATE PkgConfig::JEMALLOC)
    target_compile_definitions(${target} PRIVATE ADAS_ALLOCATOR_JEMALLOC=1)
  endif()
endfunction()
