# The Python module eisp (SPEC §8), built into build/python/ (a folder for PYTHONPATH; the
# install script scripts/python_install.sh points the interpreters at it): the package
# build/python/eisp/ holds __init__.py and the compiled _eisp*.so.
# Debian's interpreter and headers (python3-dev) are used where they exist; the module's ABI
# (cpython-3XY) then fits every CPython of the same X.Y.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for and tested with")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(EISP_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "the folder for PYTHONPATH")
# NO_EXTRAS: no link-time optimisation or stripping (the work is in the static library).
pybind11_add_module(eisp_python NO_EXTRAS
  eisp_module.cpp
  convert.cpp
  scenario_binding.cpp
  mission_binding.cpp
  runs_binding.cpp
)
set_target_properties(eisp_python PROPERTIES OUTPUT_NAME _eisp LIBRARY_OUTPUT_DIRECTORY ${EISP_PYTHON_DIR}/eisp)
target_compile_options(eisp_python PRIVATE ${EISP_WARNINGS})
target_compile_definitions(eisp_python PRIVATE EISP_VERSION="${PROJECT_VERSION}")
target_link_libraries(eisp_python PRIVATE eisp)
# pybind11's headers, parsed once for the five binding files (docs/design.md 28).
target_precompile_headers(eisp_python PRIVATE <pybind11/pybind11.h> <pybind11/stl.h> <pybind11/numpy.h>)
configure_file(eisp/__init__.py ${EISP_PYTHON_DIR}/eisp/__init__.py COPYONLY)
