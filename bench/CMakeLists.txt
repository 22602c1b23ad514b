# Benchmarks: run on demand (scripts/bench.sh), never as tests. Each writes JSON.
add_subdirectory(master)
foreach(dir traffic vehicle vp osek)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(fip)
