add_executable(bench_osek bench_osek.cpp)
target_link_libraries(bench_osek PRIVATE adas_vp nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(bench_osek PRIVATE ADAS_FIRMWARE_DIR="${ADAS_FIRMWARE_DIR}")
add_dependencies(bench_osek fw_osek_periodic3)
