# Test tools and tool FMUs for the adapter's suites (tests/fip/test_adapter*.cpp, test_e2e*.cpp).
add_executable(fip-test-tool fip_test_tool.cpp)
target_link_libraries(fip-test-tool PRIVATE adas_fip)
# Races the real tool to the adapter's port at start-up (test_adapter_security: Impostor.*).
add_executable(fip-impostor fip_impostor.cpp)
target_link_libraries(fip-impostor PRIVATE adas_fip)

set(echo ${CMAKE_CURRENT_SOURCE_DIR}/echo.json)
adas_add_tool_fmu(echo VARIABLES ${echo} TOOL fip-test-tool)
adas_add_tool_fmu(echo_tcp VARIABLES ${echo} TOOL fip-test-tool TRANSPORT tcp)
adas_add_tool_fmu(echo_bundled VARIABLES ${echo} TOOL fip-test-tool BUNDLE_TOOL)
# Misbehaving tools: each fails in the step starting at t = 0.5 s, or at start-up.
adas_add_tool_fmu(echo_crash VARIABLES ${echo} TOOL fip-test-tool ARGS --crash-at 0.5)
adas_add_tool_fmu(echo_hang VARIABLES ${echo} TOOL fip-test-tool ARGS --hang-at 0.5)
adas_add_tool_fmu(echo_garbage VARIABLES ${echo} TOOL fip-test-tool ARGS --garbage-at 0.5)
adas_add_tool_fmu(echo_exit_at_start VARIABLES ${echo} TOOL fip-test-tool ARGS --exit-at-start)
# In-process (docs/fip.md "In-process tools"; tests/fip/test_adapter_in_process.cpp): the echo as a library, once
# more allowing one instance per process, and failing with an exception at t = 0.5 s.
adas_add_tool_module(fip-test-fip SOURCES fip_test_tool.cpp LIBRARIES adas_fip)
adas_add_tool_module(fip-test-once-fip SOURCES fip_test_tool.cpp LIBRARIES adas_fip DEFINITIONS ECHO_MAX_INSTANCES=1)
adas_add_tool_fmu(echo_inproc VARIABLES ${echo} TOOL fip-test-tool IN_PROCESS fip-test-fip)
adas_add_tool_fmu(echo_once VARIABLES ${echo} TOOL fip-test-tool IN_PROCESS fip-test-once-fip)
adas_add_tool_fmu(echo_throw VARIABLES ${echo} TOOL fip-test-tool IN_PROCESS fip-test-fip ARGS --throw-at 0.5)
adas_add_tool_fmu(echo_slow VARIABLES ${echo} TOOL fip-test-tool IN_PROCESS fip-test-fip ARGS --spin-us 400)
adas_add_tool_fmu(echo_crash_inproc VARIABLES ${echo} TOOL fip-test-tool IN_PROCESS fip-test-fip ARGS --crash-at 0.5)
