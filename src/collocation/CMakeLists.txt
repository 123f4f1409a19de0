target_sources(hrom_collocation PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/guess.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/inputs.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/parallel.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/problem_data.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/solution.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/transcription_core_dynamic.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/transcription_core_4x1.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/transcription_core_12x4.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/transcription_core_13x4.cpp)
