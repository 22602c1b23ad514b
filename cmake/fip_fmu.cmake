# adas_add_tool_fmu(<name>
#     VARIABLES <list.json>            # the tool FMU's variable list (docs/fip.md, "Variable lists")
#     TOOL <executable target>          # started by the adapter; its absolute build path goes into fip.json
#     [ARGS <args>...]                  # appended to the list's tool args (${FIP_ENDPOINT}, ${FMU_RESOURCES} expand)
#     [ENV <NAME=VALUE>...]             # added to the tool's environment
#     [RESOURCES <files>...]            # copied into resources/
#     [MODEL_IDENTIFIER <id>]           # default: <name>
#     [TRANSPORT unix|tcp]              # default: the list's, else unix
#     [IN_PROCESS <module target>]      # the tool as an in-process library (ADAS_FIP_TOOL_MODULE; docs/fip.md)
#     [BUNDLE_TOOL])                    # copy the tool into resources/ so the .fmu can move to another machine
#
# Lays out a FIP tool-coupling FMU in build/fmus/<name>/ — modelDescription.xml and resources/fip.json written by
# fip-package, binaries/linux64/<id>.so a copy of the one generic adapter (fip_adapter) — and zips it to
# build/fmus/<name>.fmu. Target: <name>_fmu (also listed in the global property ADAS_TOOL_FMUS).
# adas_add_tool_module(<target> SOURCES <files>... LIBRARIES <libs>...): the in-process build of a FIP tool, a
# shared library exporting only the entry of in_process.h (its static libraries stay private to it).
function(adas_add_tool_module target)
  cmake_parse_arguments(M "" "" "SOURCES;LIBRARIES;DEFINITIONS" ${ARGN})
  add_library(${target} MODULE ${M_SOURCES})
  target_link_libraries(${target} PRIVATE ${M_LIBRARIES})
  target_compile_definitions(${target} PRIVATE ADAS_FIP_MODULE ${M_DEFINITIONS})
  set_target_properties(${target} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
  target_link_options(${target} PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL -Wl,-Bsymbolic)
endfunction()

function(adas_add_tool_fmu name)
  cmake_parse_arguments(F "BUNDLE_TOOL" "VARIABLES;TOOL;MODEL_IDENTIFIER;TRANSPORT;IN_PROCESS" "ARGS;ENV;RESOURCES" ${ARGN})
  if(NOT F_VARIABLES OR NOT F_TOOL)
    message(FATAL_ERROR "adas_add_tool_fmu(${name}): VARIABLES and TOOL are required")
  endif()
  if(NOT TARGET fip_adapter OR NOT TARGET fip-package)
    message(FATAL_ERROR "adas_add_tool_fmu(${name}): the targets fip_adapter and fip-package must be defined first "
                        "(add_subdirectory(fip/adapter) and fip/tools before the tool FMUs)")
  endif()
  get_filename_component(list ${F_VARIABLES} ABSOLUTE)
  set(id ${name})
  if(F_MODEL_IDENTIFIER)
    set(id ${F_MODEL_IDENTIFIER})
  endif()
  set(root ${ADAS_FMU_DIR}/${name})

  set(args --variables ${list} --out ${root} --name ${name} --model-identifier ${id} --tool $<TARGET_FILE:${F_TOOL}>)
  if(F_BUNDLE_TOOL)
    list(APPEND args --bundle-tool)
  endif()
  foreach(a IN LISTS F_ARGS)
    list(APPEND args --arg ${a})
  endforeach()
  foreach(e IN LISTS F_ENV)
    list(APPEND args --env ${e})
  endforeach()
  if(F_TRANSPORT)
    list(APPEND args --transport ${F_TRANSPORT})
  endif()
  set(module_deps)
  if(F_IN_PROCESS)
    list(APPEND args --in-process $<TARGET_FILE:${F_IN_PROCESS}>)
    set(module_deps ${F_IN_PROCESS} $<TARGET_FILE:${F_IN_PROCESS}>)
  endif()
  set(generated ${root}/modelDescription.xml ${root}/resources/fip.json)
  # The tool is a dependency even when not bundled: building the FMU must build what it runs.
  add_custom_command(OUTPUT ${generated}
    COMMAND fip-package ${args}
    DEPENDS fip-package ${list} ${F_TOOL} $<TARGET_FILE:${F_TOOL}> ${module_deps}
    COMMENT "Generating the FIP tool FMU description of ${name}" VERBATIM)

  set(binary ${root}/binaries/linux64/${id}.so)
  add_custom_command(OUTPUT ${binary}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${root}/binaries/linux64
    # Without its debug information (10 MB → 1 MB): every run unpacks every FMU, and inflating four 10 MB adapters
    # cost ≈ 0.3 s of each adas-cosim start. build/lib/fip_adapter.so keeps it for the debugger.
    COMMAND ${CMAKE_OBJCOPY} --strip-debug $<TARGET_FILE:fip_adapter> ${binary}
    DEPENDS fip_adapter $<TARGET_FILE:fip_adapter> VERBATIM)

  set(resource_copies)
  foreach(r IN LISTS F_RESOURCES)
    get_filename_component(ra ${r} ABSOLUTE)
    get_filename_component(rn ${r} NAME)
    add_custom_command(OUTPUT ${root}/resources/${rn}
      COMMAND ${CMAKE_COMMAND} -E copy ${ra} ${root}/resources/${rn}
      DEPENDS ${ra} VERBATIM)
    list(APPEND resource_copies ${root}/resources/${rn})
  endforeach()

  add_custom_command(OUTPUT ${ADAS_FMU_DIR}/${name}.fmu
    COMMAND ${CMAKE_COMMAND} -E rm -f ${ADAS_FMU_DIR}/${name}.fmu
    COMMAND ${CMAKE_COMMAND} -E tar cf ${ADAS_FMU_DIR}/${name}.fmu --format=zip
            modelDescription.xml binaries resources
    WORKING_DIRECTORY ${root}
    DEPENDS ${generated} ${binary} ${resource_copies}
    COMMENT "Packaging tool FMU ${name}.fmu" VERBATIM)
  add_custom_target(${name}_fmu ALL DEPENDS ${ADAS_FMU_DIR}/${name}.fmu)
  set_property(GLOBAL APPEND PROPERTY ADAS_TOOL_FMUS ${name}_fmu)
endfunction()
