# adas_add_fmu(<name>
#     MODEL_DESCRIPTION <modelDescription.xml.in>   # configured: @FMU_GUID@ @FMU_MODEL_IDENTIFIER@ @FMU_NAME@
#     SOURCES <c/c++ sources>...
#     [MODEL_IDENTIFIER <id>]                       # default: <name>
#     [LIBRARIES <targets>...]
#     [RESOURCES <files>...]                        # copied into resources/
#     [COMPILE_DEFINITIONS <defs>...]
#     [GUID <guid>])                                # default: a name-based UUID, stable across builds
#
# Builds binaries/linux64/<id>.so, lays the FMU out unpacked in build/fmus/<name>/ and zips it to
# build/fmus/<name>.fmu. The binary gets FMU_GUID and FMU_MODEL_IDENTIFIER as string macros so it can check the GUID
# it is instantiated with.
function(adas_add_fmu name)
  cmake_parse_arguments(F "" "MODEL_DESCRIPTION;MODEL_IDENTIFIER;GUID" "SOURCES;LIBRARIES;RESOURCES;COMPILE_DEFINITIONS" ${ARGN})
  if(NOT F_MODEL_DESCRIPTION OR NOT F_SOURCES)
    message(FATAL_ERROR "adas_add_fmu(${name}): MODEL_DESCRIPTION and SOURCES are required")
  endif()
  set(id ${name})
  if(F_MODEL_IDENTIFIER)
    set(id ${F_MODEL_IDENTIFIER})
  endif()
  set(guid ${F_GUID})
  if(NOT guid)
    string(UUID guid NAMESPACE 6ba7b811-9dad-11d1-80b4-00c04fd430c8 NAME "adas-cosim/${name}" TYPE SHA1)
    set(guid "{${guid}}")
  endif()
  set(root ${ADAS_FMU_DIR}/${name})
  set(FMU_GUID ${guid})
  set(FMU_MODEL_IDENTIFIER ${id})
  set(FMU_NAME ${name})
  configure_file(${F_MODEL_DESCRIPTION} ${root}/modelDescription.xml @ONLY)
  file(MAKE_DIRECTORY ${root}/resources ${root}/binaries/linux64)
  # An empty resources/ would vanish from the zip; a marker keeps the folder (FMI 2.0 §2.3 lists it as optional).
  file(WRITE ${root}/resources/.fmu-resources "resources of ${name}\n")
  set(resource_copies)
  foreach(r IN LISTS F_RESOURCES)
    get_filename_component(rn ${r} NAME)
    add_custom_command(OUTPUT ${root}/resources/${rn}
      COMMAND ${CMAKE_COMMAND} -E copy ${r} ${root}/resources/${rn}
      DEPENDS ${r} VERBATIM)
    list(APPEND resource_copies ${root}/resources/${rn})
  endforeach()

  add_library(fmu_${name} MODULE ${F_SOURCES})
  set_target_properties(fmu_${name} PROPERTIES
    PREFIX "" OUTPUT_NAME ${id}
    LIBRARY_OUTPUT_DIRECTORY ${root}/binaries/linux64
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden)
  target_include_directories(fmu_${name} PRIVATE ${PROJECT_SOURCE_DIR}/fmi_master/include)
  target_compile_definitions(fmu_${name} PRIVATE ADAS_FMI2_DECLARE_FUNCTIONS
    FMU_GUID="${guid}" FMU_MODEL_IDENTIFIER="${id}" ${F_COMPILE_DEFINITIONS})
  if(F_LIBRARIES)
    target_link_libraries(fmu_${name} PRIVATE ${F_LIBRARIES})
  endif()

  add_custom_command(OUTPUT ${ADAS_FMU_DIR}/${name}.fmu
    COMMAND ${CMAKE_COMMAND} -E rm -f ${ADAS_FMU_DIR}/${name}.fmu
    COMMAND ${CMAKE_COMMAND} -E tar cf ${ADAS_FMU_DIR}/${name}.fmu --format=zip
            modelDescription.xml binaries resources
    WORKING_DIRECTORY ${root}
    DEPENDS fmu_${name} ${root}/modelDescription.xml ${resource_copies}
    COMMENT "Packaging FMU ${name}.fmu" VERBATIM)
  add_custom_target(${name}_fmu ALL DEPENDS ${ADAS_FMU_DIR}/${name}.fmu)
  set_property(GLOBAL APPEND PROPERTY ADAS_FMUS ${name}_fmu)
endfunction()
