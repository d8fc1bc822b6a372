# The Python package `perigran` (pybind11): build/python/perigran holds the extension _core and
# the package's .py files, so `PYTHONPATH=build/python python3 -c "import perigran"` works after
# scripts/build; `cmake --install` puts the package where the prefix's Python finds it.
# Debian's Python (with Debian's numpy, pandas and xarray), not the first python3 on PATH (a
# pyenv or venv Python without them), unless -DPython3_EXECUTABLE says otherwise.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "perigran: pybind11 or Python's headers not found: no Python module (Debian: pybind11-dev python3-dev)")
  set(PERIGRAN_PYTHON OFF PARENT_SCOPE)
  return()
endif()
set(PERIGRAN_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/perigran)
pybind11_add_module(perigran_python MODULE module.cpp)
set_target_properties(perigran_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${PERIGRAN_PYTHON_DIR})
target_link_libraries(perigran_python PRIVATE perigran_sim perigran_analysis)
if(PERIGRAN_RENDER) # frames through perigran render's reader
  target_link_libraries(perigran_python PRIVATE perigran_render)
  target_compile_definitions(perigran_python PRIVATE PERIGRAN_HAVE_RENDER)
endif()
set(PERIGRAN_PYTHON_FILES __init__.py analysis.py files.py)
foreach(file ${PERIGRAN_PYTHON_FILES})
  configure_file(perigran/${file} ${PERIGRAN_PYTHON_DIR}/${file} COPYONLY)
endforeach()
# Where the prefix's Python looks: under /usr/local, Debian's Python has
# /usr/local/lib/python3.X/dist-packages on sys.path.
set(PERIGRAN_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/perigran CACHE STRING
    "where cmake --install puts the Python package, under the prefix")
install(TARGETS perigran_python LIBRARY DESTINATION ${PERIGRAN_PYTHON_INSTALL_DIR})
list(TRANSFORM PERIGRAN_PYTHON_FILES PREPEND perigran/)
install(FILES ${PERIGRAN_PYTHON_FILES} DESTINATION ${PERIGRAN_PYTHON_INSTALL_DIR})
set(PERIGRAN_PYTHON ON PARENT_SCOPE)
set(PERIGRAN_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE) # for the tests
