# The Python module's tests (python/tests, pytest) and the executed notebook
# (examples/notebooks/paper.ipynb), run by ctest with the build's module on PYTHONPATH.
if(NOT PERIGRAN_PYTHON)
  return()
endif()
set(PERIGRAN_PYTHON_TEST_ENV
    PYTHONPATH=${CMAKE_BINARY_DIR}/python
    PERIGRAN_EXECUTABLE=$<TARGET_FILE:perigran>
    PERIGRAN_SOURCE_DIR=${PROJECT_SOURCE_DIR})
add_test(NAME Python.Pytest
         COMMAND ${PERIGRAN_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.py
                 ${PROJECT_SOURCE_DIR}/python/tests)
set_tests_properties(Python.Pytest PROPERTIES ENVIRONMENT "${PERIGRAN_PYTHON_TEST_ENV}"
                     SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME Python.Notebook
         COMMAND ${PERIGRAN_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_notebook.py
                 ${PROJECT_SOURCE_DIR}/examples/notebooks/paper.ipynb
                 ${CMAKE_CURRENT_BINARY_DIR}/notebooks)
set_tests_properties(Python.Notebook PROPERTIES ENVIRONMENT "${PERIGRAN_PYTHON_TEST_ENV}"
                     SKIP_RETURN_CODE 77 TIMEOUT 600)
