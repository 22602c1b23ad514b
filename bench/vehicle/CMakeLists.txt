# bench_vehicle: wall time per simulated second of the ODE vehicle at 1 ms sub-steps (docs/vehicle.md "Benchmark").
if(NOT TARGET adas_vehicle)
  return()
endif()
add_executable(bench_vehicle bench_vehicle.cpp)
target_link_libraries(bench_vehicle PRIVATE adas_vehicle nlohmann_json::nlohmann_json)
target_compile_definitions(bench_vehicle PRIVATE ADAS_BENCH_NET_DIR="${PROJECT_BINARY_DIR}/sumo_nets")
# bench_manoeuvres: the vehicle against standard manoeuvres (docs/manoeuvres.md): steady-state circular driving,
# the ISO 3888-1 double lane change, braking from 100 km/h.
add_executable(bench_manoeuvres bench_manoeuvres.cpp)
target_link_libraries(bench_manoeuvres PRIVATE adas_vehicle nlohmann_json::nlohmann_json)
target_compile_definitions(bench_manoeuvres PRIVATE ADAS_VEHICLE_DIR="${PROJECT_SOURCE_DIR}/vehicle_dyn/vehicles")
