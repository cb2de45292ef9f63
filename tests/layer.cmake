# Layering (#12 items 3-6). build_nompi: a tree configured with -DAFSIM_MPI=OFF in a scratch
# directory, built once (-j2: the command and the unit tests), its unit tests run, MPI refused
# with a clear error (tests/build_nompi.sh). It builds a second tree (minutes: 17 min on the
# shared 2-core machine under load), so it is label `slow` and configuration `slow`: a plain
# `ctest` (and `make test`) leaves it out, `ctest -C slow -L slow` runs it.
if(NOT AFSIM_SANITIZE)
  add_test(NAME build_nompi CONFIGURATIONS slow
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build_nompi.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(build_nompi PROPERTIES LABELS slow TIMEOUT 2400 RUN_SERIAL TRUE
    ENVIRONMENT "AFSIM_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endif()

# In a tree without MPI (-DAFSIM_MPI=OFF), the tests that run mpirun are not run: the
# distributed 2D runs (cli_2d), MPI sweeps (cli_sweep), the README's mpirun lines
# (cli_readme) and the digests that include a distributed run (bitcompare_fast).
# (Deferred to the end of tests/: bitcompare_fast is added by a group included after this one.)
function(afsim_layer_skip_mpi_tests)
  foreach(t cli_2d cli_sweep cli_readme bitcompare_fast)
    if(TEST ${t})
      set_tests_properties(${t} PROPERTIES DISABLED TRUE)
    endif()
  endforeach()
endfunction()
if(NOT AFSIM_MPI)
  cmake_language(DEFER CALL afsim_layer_skip_mpi_tests)
endif()
