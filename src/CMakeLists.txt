# Each folder of src/ adds its own translation units to the one library target.
target_sources(hrom PRIVATE
  core/instantiate.cpp
  core/thrusters.cpp)
foreach(sub io collocation gait control sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
