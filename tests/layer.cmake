# Layering (#12 items 3-6). build_nompi: a tree configured with -DAFSIM_MPI=OFF in a scratch
# directory, built once (-j2), its whole ctest run (what needs MPI skipped), MPI refused
# with a clear error (tests/build_nompi.sh). It builds and tests a second tree (7 min on the
# shared 2-core machine at a load of 4; the build alone took 17 min under a load of 24), so
# it is label `slow` and configuration `slow`: a plain `ctest` (and `make test`) leaves it
# out, `ctest -C slow -L slow` runs it.
if(NOT AFSIM_SANITIZE)
  add_test(NAME build_nompi CONFIGURATIONS slow
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build_nompi.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(build_nompi PROPERTIES LABELS slow TIMEOUT 3600 RUN_SERIAL TRUE
    ENVIRONMENT "AFSIM_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endif()

# In a tree without MPI (-DAFSIM_MPI=OFF) every test runs: a check that needs MPI is skipped
# on its own, with a line saying so (have_mpi in tests/clitest.sh, from afsim --build-info),
# and cli_mpirefine, all of it MPI, is reported "Skipped" (exit 77, tests/CMakeLists.txt).
