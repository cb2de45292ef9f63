# The Python module `afsim` (python/afsim: a thin package over the C extension afsim._core,
# which links libafsim.so): built when Python 3 with its headers and numpy are present
# (Debian: python3-dev, python3-numpy), importable from the build tree with
# PYTHONPATH=BUILD/python, installed by `make install` (docs/python.md).
option(AFSIM_PYTHON "Build the Python module when Python 3 and numpy are found" ON)
if(AFSIM_SANITIZE)
  set(AFSIM_PYTHON OFF) # an extension built with ASan cannot be loaded by a plain interpreter
endif()
if(AFSIM_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3) # Debian's interpreter, where python3-numpy is
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
endif()
set(AFSIM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
  "where `make install` puts the Python package, relative to the prefix (Debian's layout)")
if(AFSIM_PYTHON AND Python3_FOUND AND Python3_NumPy_FOUND)
  set(AFSIM_PYTHON_BUILT ON)
  set(AFSIM_PYDIR ${PROJECT_BINARY_DIR}/python/afsim)
  Python3_add_library(afsim_python MODULE WITH_SOABI ${PROJECT_SOURCE_DIR}/python/src/core.c
    ${PROJECT_SOURCE_DIR}/python/src/h5read.c ${PROJECT_SOURCE_DIR}/python/src/tools.c
    ${PROJECT_SOURCE_DIR}/python/src/build.c)
  set_target_properties(afsim_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${AFSIM_PYDIR}
    INSTALL_RPATH "$ORIGIN/../../../../${CMAKE_INSTALL_LIBDIR}")
  target_compile_definitions(afsim_python PRIVATE NPY_NO_DEPRECATED_API=NPY_1_7_API_VERSION)
  target_link_libraries(afsim_python PRIVATE afsim_shared Python3::NumPy PkgConfig::HDF5)
  # the pure-Python part, copied next to the extension at every build
  file(GLOB AFSIM_PY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/afsim/*.py)
  set(AFSIM_PY_COPIES)
  foreach(src ${AFSIM_PY_SOURCES})
    get_filename_component(name ${src} NAME)
    add_custom_command(OUTPUT ${AFSIM_PYDIR}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${AFSIM_PYDIR}/${name}
      DEPENDS ${src} VERBATIM)
    list(APPEND AFSIM_PY_COPIES ${AFSIM_PYDIR}/${name})
  endforeach()
  add_custom_target(afsim_python_files ALL DEPENDS ${AFSIM_PY_COPIES})
  add_dependencies(afsim_python afsim_python_files)
  install(TARGETS afsim_python LIBRARY DESTINATION ${AFSIM_PYTHON_INSTALL_DIR}/afsim)
  install(FILES ${AFSIM_PY_SOURCES} DESTINATION ${AFSIM_PYTHON_INSTALL_DIR}/afsim)
  message(STATUS "Python module afsim: ${Python3_EXECUTABLE} (numpy ${Python3_NumPy_VERSION})")
else()
  set(AFSIM_PYTHON_BUILT OFF)
  message(STATUS "Python module afsim not built (needs Python 3 headers and numpy: python3-dev python3-numpy)")
endif()
