# The Python package `uavrelay` (docs/PYTHON.md): build/python/uavrelay/ holds __init__.py and
# the compiled extension _uavrelay, so `PYTHONPATH=build/python python3 -c 'import uavrelay'`.
set(UAVRELAY_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/uavrelay)

# No link-time optimization (pybind11's default in Release): the module is a thin front over the
# library, and its LTO link was the slowest step of a fresh build.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(uavrelay_python MODULE src/module.cpp src/view.cpp src/guards.cpp src/robust.cpp src/fleet.cpp)
set_target_properties(uavrelay_python PROPERTIES
  OUTPUT_NAME _uavrelay
  LIBRARY_OUTPUT_DIRECTORY ${UAVRELAY_PYTHON_PACKAGE_DIR})
target_compile_options(uavrelay_python PRIVATE -Wall -Wextra)
target_compile_definitions(uavrelay_python PRIVATE UAVRELAY_VERSION="${PROJECT_VERSION}")
target_link_libraries(uavrelay_python PRIVATE uavrelay)

# The pure-Python part; configure_file re-copies it whenever it changes.
configure_file(uavrelay/__init__.py ${UAVRELAY_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)

# `cmake --install`: the package into the interpreter's layout under the install prefix
# (Debian: <prefix>/lib/python3.X/dist-packages, which /usr/bin/python3 searches for /usr/local).
if(EXISTS /etc/debian_version)
  set(_uavrelay_site dist-packages)
else()
  set(_uavrelay_site site-packages)
endif()
set(UAVRELAY_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/${_uavrelay_site}"
    CACHE STRING "Where `cmake --install` puts the uavrelay Python package (relative to the prefix)")
install(TARGETS uavrelay_python LIBRARY DESTINATION ${UAVRELAY_PYTHON_INSTALL_DIR}/uavrelay)
install(FILES uavrelay/__init__.py DESTINATION ${UAVRELAY_PYTHON_INSTALL_DIR}/uavrelay)
