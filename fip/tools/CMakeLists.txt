# fip-package: variable list → modelDescription.xml + resources/fip.json of a tool FMU (cmake/fip_fmu.cmake).
add_executable(fip-package fip_package.cpp)
target_link_libraries(fip-package PRIVATE nlohmann_json::nlohmann_json)
