# cmake -DHROM_WALK=<hrom-walk> -DCONFIG_DIR=<config/> -DCOMMITTED=<docs/config.md> -DOUT=<file> -P check_config_docs.cmake
# Regenerates docs/config.md with `hrom-walk --list-keys=markdown` and fails, printing the
# difference and the command that refreshes the file, when the committed page differs.
cmake_minimum_required(VERSION 3.16)
foreach(v HROM_WALK CONFIG_DIR COMMITTED OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_config_docs: -D${v}=... is required")
  endif()
endforeach()
# The shipped config of this source tree, whichever build folder runs the test.
set(ENV{HROM_CONFIG_DIR} "${CONFIG_DIR}")
execute_process(COMMAND "${HROM_WALK}" --list-keys=markdown OUTPUT_FILE "${OUT}" ERROR_VARIABLE err
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_config_docs: hrom-walk --list-keys=markdown failed (${rc}): ${err}")
endif()
file(READ "${OUT}" generated)
file(READ "${COMMITTED}" committed)
if(generated STREQUAL committed)
  message(STATUS "check_config_docs: ${COMMITTED} is up to date")
  return()
endif()
find_program(DIFF diff)
if(DIFF)
  execute_process(COMMAND "${DIFF}" -u "${COMMITTED}" "${OUT}" OUTPUT_VARIABLE d)
  message("${d}")
endif()
message(FATAL_ERROR "check_config_docs: ${COMMITTED} is stale (the config schema or the shipped config "
        "changed). Refresh it with `make config-docs` (or: HROM_CONFIG_DIR=config "
        "<build>/apps/hrom-walk --list-keys=markdown > docs/config.md) and commit it.")
