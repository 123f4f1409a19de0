# install_consumer: `cmake --install` this build tree into a scratch prefix, then
# configure, build and run the separate project tests/install/consumer/ against it with
# find_package(hrom), and run the installed hrom-walk from another folder.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONFIG=$<CONFIG>
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    # A sanitized libhrom.a needs the consumer built with the same sanitizers.
    "-DCONSUMER_FLAGS=$<$<BOOL:${HROM_SANITIZE}>:-fsanitize=address,undefined>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 LABELS "install")
