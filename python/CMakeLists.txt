# The Python module `quicksand` (docs/python.md), built with Debian's pybind11 for the Python that
# Python_EXECUTABLE names (/usr/bin/python3 unless told otherwise). It links the command's own
# library, so that a script runs the same code as the command line.
pybind11_add_module(quicksand_python NO_EXTRAS quicksand_module.cpp)
set_target_properties(quicksand_python PROPERTIES
  OUTPUT_NAME quicksand
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(quicksand_python PRIVATE quicksand_app)
