cmake_minimum_required(VERSION 3.18)
project(afsim VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O3")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(AFSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AFSIM_NATIVE "Optimise for the build machine (-march=native; OFF for portable binaries)" ON)

add_compile_options(-Wall -Wextra -Werror -D_DEFAULT_SOURCE)
if(AFSIM_NATIVE)
  add_compile_options(-march=native)
endif()
if(AFSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
# HDF5 linked statically when Debian's archive is there: the shared library drags in libcurl
# and about 25 more libraries (its ROS3 driver), 11 ms of dynamic loading per process, a
# third of a short run's cost; the static archive pulls in only what afsim calls.
find_file(AFSIM_HDF5_STATIC libhdf5.a PATHS ${HDF5_LIBRARY_DIRS} NO_DEFAULT_PATH)
# HDF5's high-level library: dimension scales (H5DS) of run files
find_file(AFSIM_HDF5_HL_STATIC libhdf5_hl.a PATHS ${HDF5_LIBRARY_DIRS} NO_DEFAULT_PATH)
find_library(AFSIM_HDF5_HL hdf5_hl PATHS ${HDF5_LIBRARY_DIRS} NO_DEFAULT_PATH REQUIRED)
option(AFSIM_STATIC_HDF5 "Link HDF5 statically (faster start-up)" ON)
if(AFSIM_STATIC_HDF5 AND AFSIM_HDF5_STATIC AND AFSIM_HDF5_HL_STATIC)
  find_library(SZ_LIB sz REQUIRED)
  find_library(AEC_LIB aec REQUIRED)
  find_library(Z_LIB z REQUIRED)
  add_library(afsim_hdf5 INTERFACE)
  target_include_directories(afsim_hdf5 INTERFACE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(afsim_hdf5 INTERFACE ${AFSIM_HDF5_HL_STATIC} ${AFSIM_HDF5_STATIC} ${SZ_LIB} ${AEC_LIB} ${Z_LIB} dl pthread m)
else()
  add_library(afsim_hdf5 INTERFACE)
  target_link_libraries(afsim_hdf5 INTERFACE ${AFSIM_HDF5_HL} PkgConfig::HDF5)
endif()
find_library(FFTW3_OMP_LIB fftw3_omp REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
include(cmake/mpi.cmake)

# The library: every source under src/ (one file per stepper, analysis, ...).
file(GLOB_RECURSE AFSIM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)
list(FILTER AFSIM_SOURCES EXCLUDE REGEX "${AFSIM_MPI_SOURCES_OUT}")
# Development aid: leave out sources matching a regex (e.g. work in progress of others).
set(AFSIM_EXCLUDE "" CACHE STRING "regex of library sources to leave out of the build")
if(AFSIM_EXCLUDE)
  list(FILTER AFSIM_SOURCES EXCLUDE REGEX "${AFSIM_EXCLUDE}")
endif()
# Compiled once, position-independent, into both the static library (the afsim command,
# the tests) and the shared one (installed; the Python module links it), so both give the
# same results to the bit. -fno-semantic-interposition keeps -fPIC from blocking inlining.
add_library(afsim_objects OBJECT ${AFSIM_SOURCES})
set_target_properties(afsim_objects PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET default)
target_compile_options(afsim_objects PRIVATE -fno-semantic-interposition)
target_include_directories(afsim_objects PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(afsim_objects PRIVATE AFSIM_VERSION_STRING="${PROJECT_VERSION}" ${AFSIM_MPI_DEFINITIONS})
set(AFSIM_DEPS_NO_HDF5 ${FFTW3_MPI_LIB} ${FFTW3_OMP_LIB} PkgConfig::FFTW3 PkgConfig::LAPACKE
  PkgConfig::OPENBLAS PkgConfig::PLPLOT PkgConfig::INIH OpenMP::OpenMP_C ${AFSIM_MPI_TARGET} m)
target_link_libraries(afsim_objects PRIVATE ${AFSIM_DEPS_NO_HDF5} PkgConfig::HDF5)

add_library(afsim STATIC $<TARGET_OBJECTS:afsim_objects>)
target_include_directories(afsim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(afsim PUBLIC ${AFSIM_DEPS_NO_HDF5} afsim_hdf5)

# The shared library: Debian's libhdf5.a is not position-independent (relocation
# R_X86_64_PC32 against H5CX_init_g), so libafsim.so links the shared HDF5 (docs/install.md).
add_library(afsim_shared SHARED $<TARGET_OBJECTS:afsim_objects>)
set_target_properties(afsim_shared PROPERTIES OUTPUT_NAME afsim VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR} EXPORT_NAME afsim)
target_include_directories(afsim_shared PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(afsim_shared PRIVATE ${AFSIM_DEPS_NO_HDF5} ${AFSIM_HDF5_HL} PkgConfig::HDF5)
target_link_options(afsim_shared PRIVATE -Wl,--no-undefined)

# The command: app/ only parses arguments and calls the library.
file(GLOB AFSIM_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/app/*.c)
add_executable(afsim_cli ${AFSIM_APP_SOURCES})
set_target_properties(afsim_cli PROPERTIES OUTPUT_NAME afsim)
target_include_directories(afsim_cli PRIVATE ${PROJECT_SOURCE_DIR}/app)
target_compile_definitions(afsim_cli PRIVATE ${AFSIM_MPI_DEFINITIONS})
target_link_libraries(afsim_cli PRIVATE afsim)

enable_testing()
include(cmake/install.cmake)
include(cmake/python.cmake)
add_subdirectory(tests)
add_subdirectory(bench)
