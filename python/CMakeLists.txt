# The Python module vsdm (docs/python.md): numpy arrays in and out; the
# libraries and the tool's commands (vsdm_cli) do the work, so the module
# runs the same checks and pipeline and reports what the tool reports. The
# binding's translation units only convert: no CGAL, no Mesh_3 here.
#
# Built for Debian's /usr/bin/python3 (the one that sees python3-numpy and
# python3-meshio), not for whatever python3 comes first on PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "the Python module needs pybind11 (Debian: apt-get install python3-pybind11 pybind11-dev); "
                      "configure with -DVSDM_BUILD_PYTHON=OFF to build without it")
endif()

pybind11_add_module(vsdm_python NO_EXTRAS
  module.cpp   # the functions and their docstrings
  arrays.cpp   # numpy arrays <-> TetMesh, the arrays' digest
  errors.cpp   # vsdm.Error, vsdm.FileError, vsdm.InputError
)
# The module is build/python/vsdm.<abi>.so: PYTHONPATH=build/python.
set_target_properties(vsdm_python PROPERTIES OUTPUT_NAME vsdm LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_include_directories(vsdm_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(vsdm_python PRIVATE vsdm_cli)

if(VSDM_BUILD_TESTS)
  # The pytest suite (python/tests/), with the tool beside it for the
  # comparisons with the command line.
  add_test(NAME python
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_BINARY_DIR}/pytest-python
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(python PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VSDM_BINARY=$<TARGET_FILE:vsdm>;VSDM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 900)
endif()
