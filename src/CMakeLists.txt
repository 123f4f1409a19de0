# Each folder of src/ adds its own translation units to its layer's library: core/ to
# hrom_core, solvers/ and collocation/ to hrom_collocation, the others to hrom.
target_sources(hrom_core PRIVATE
  core/instantiate.cpp
  core/thrusters.cpp)
foreach(sub io solvers collocation gait control sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
