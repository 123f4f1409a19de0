target_sources(hrom PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/ipopt_adapter.cpp)
