# MPI (optional): the distributed spectral back-end (src/spectral/spectral_mpi.c), distributed
# runs (src/core/run_mpi.c) and the MPI sweep engine (src/sweep/engine.c). -DAFSIM_MPI=OFF
# builds without mpi.h and fftw3-mpi: spectral_nompi.c and run_nompi.c take their place and
# refuse, with "this afsim was built without MPI", what needs MPI (mpirun of afsim run or
# afsim sweep); the tests that need MPI are not registered (tests/layer.cmake).
# Default: ON when MPI and FFTW's MPI library are found.
find_package(MPI QUIET COMPONENTS C)
find_library(FFTW3_MPI_LIB fftw3_mpi)
if(MPI_C_FOUND AND FFTW3_MPI_LIB)
  set(AFSIM_MPI_DEFAULT ON)
else()
  set(AFSIM_MPI_DEFAULT OFF)
endif()
option(AFSIM_MPI "Build the MPI parts (distributed 2D runs, MPI sweeps; needs MPI and fftw3-mpi)" ${AFSIM_MPI_DEFAULT})
if(AFSIM_MPI)
  if(NOT MPI_C_FOUND OR NOT FFTW3_MPI_LIB)
    message(FATAL_ERROR "AFSIM_MPI=ON needs MPI (libopenmpi-dev) and FFTW's MPI library (libfftw3-mpi-dev); "
                        "or configure with -DAFSIM_MPI=OFF")
  endif()
  set(AFSIM_MPI_TARGET MPI::MPI_C)
  set(AFSIM_MPI_DEFINITIONS AFSIM_HAVE_MPI=1)
  set(AFSIM_MPI_SOURCES_OUT "_nompi\\.c$")
else()
  set(AFSIM_MPI_TARGET "")
  set(AFSIM_MPI_DEFINITIONS "")
  set(FFTW3_MPI_LIB "")
  set(MPI_C_LIBRARIES "")
  set(AFSIM_MPI_SOURCES_OUT "src/spectral/spectral_mpi\\.c$|src/core/run_mpi\\.c$")
endif()
message(STATUS "afsim: MPI ${AFSIM_MPI}")
