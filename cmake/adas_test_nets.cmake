# adas_plain_test_net(<out-var> NAME <net> SOURCE_DIR <dir> OUTPUT_DIR <dir>): a small test net from plain SUMO XML
# (<dir>/<net>.nod.xml and .edg.xml) built by netconvert with the options the project's nets use (source
# coordinates kept, no turnarounds); sets <out-var> to the .net.xml path. The suites of tests/vehicle_dyn and
# tests/driver build theirs with it.
function(adas_plain_test_net out_var)
  cmake_parse_arguments(N "" "NAME;SOURCE_DIR;OUTPUT_DIR" "" ${ARGN})
  find_program(NETCONVERT netconvert)
  set(net ${N_OUTPUT_DIR}/${N_NAME}.net.xml)
  add_custom_command(OUTPUT ${net}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${N_OUTPUT_DIR}
    COMMAND ${CMAKE_COMMAND} -E env SUMO_HOME=/usr/share/sumo
            ${NETCONVERT} --node-files ${N_SOURCE_DIR}/${N_NAME}.nod.xml --edge-files ${N_SOURCE_DIR}/${N_NAME}.edg.xml
            --output-file ${net} --offset.disable-normalization true --precision 4 --no-turnarounds true
            --no-warnings true
    DEPENDS ${N_SOURCE_DIR}/${N_NAME}.nod.xml ${N_SOURCE_DIR}/${N_NAME}.edg.xml
    COMMENT "netconvert test net ${N_NAME}" VERBATIM)
  set(${out_var} ${net} PARENT_SCOPE)
endfunction()
