# Test FMUs first: the suites load them from build/fmus.
add_subdirectory(fmus)
add_subdirectory(fmi_master)
foreach(dir traffic sumo_nets vehicle_dyn vp ecu_apps driver)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
