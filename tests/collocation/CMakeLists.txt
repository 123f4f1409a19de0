hrom_add_test(test_collocation
  test_known_answers.cpp
  test_derivatives.cpp
  test_interface.cpp
  test_gauss_newton.cpp
  test_parallel.cpp
  test_heap.cpp
  test_inputs.cpp
  test_interior_point.cpp
  test_solver_failures.cpp
  test_supernodal_ldlt.cpp)
target_include_directories(test_collocation PRIVATE ${PROJECT_SOURCE_DIR}/src)

# Under the sanitizers these four files' AD instantiations were half of CI's sanitizer
# build (759 of 1583 CPU-s at -O1). At -O0 (the last -O wins) they compile in 421 s and
# the program runs in 9.4 s instead of 2.8 s (measured, ASan + UBSan). Release keeps
# the tests' -O1; the library itself stays at -O1, as the MPC walks of the e2e tests
# need it.
if(HROM_SANITIZE)
  set_source_files_properties(test_known_answers.cpp test_derivatives.cpp test_interface.cpp test_gauss_newton.cpp
                              PROPERTIES COMPILE_OPTIONS -O0)
endif()

# test_ldlt_mumps: the interior point's LDL^T against MUMPS, a factorization that pivots,
# on hard KKT matrices. Test-only dependency: Debian's sequential MUMPS (libmumps-seq-dev,
# which Ipopt's package needs too; scripts/install-deps names it). Its shared
# libdmumps_seq brings its own dependencies (libmumps_common_seq, which links the MPI
# stub libmpiseq_seq), and dmumps_c.h needs no mpi.h, so the header and that one library
# are all the test names. Without them the test is not built and not registered.
find_path(HROM_MUMPS_INCLUDE_DIR dmumps_c.h PATH_SUFFIXES MUMPS_seq mumps_seq MUMPS)
find_library(HROM_DMUMPS_SEQ_LIBRARY dmumps_seq)
if(HROM_MUMPS_INCLUDE_DIR AND HROM_DMUMPS_SEQ_LIBRARY)
  hrom_add_test(test_ldlt_mumps test_ldlt_mumps.cpp)
  target_include_directories(test_ldlt_mumps PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_include_directories(test_ldlt_mumps SYSTEM PRIVATE ${HROM_MUMPS_INCLUDE_DIR})
  target_link_libraries(test_ldlt_mumps PRIVATE ${HROM_DMUMPS_SEQ_LIBRARY})
else()
  message(STATUS "MUMPS not found (dmumps_c.h: ${HROM_MUMPS_INCLUDE_DIR}, libdmumps_seq: "
                 "${HROM_DMUMPS_SEQ_LIBRARY}): test_ldlt_mumps is not built; on Debian: apt-get install libmumps-seq-dev")
endif()
