find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/test_*.cpp is one GoogleTest program; its tests are registered one by one.
file(GLOB UAVRELAY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${UAVRELAY_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE uavrelay nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    UAVRELAY_SOURCE_DIR="${CMAKE_SOURCE_DIR}" UAVRELAY_CLI="$<TARGET_FILE:uavrelay_cli>")
  # NO_PRETTY_VALUES: a parameterized test is named by its name generator ("…/fd_served"),
  # not followed by "# GetParam() = 24-byte object <04-20 …>".
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT 600)
endforeach()

# Command-line tests: every tests/cli_*.cmake adds CTest cases that run build/uavrelay.
set(UAVRELAY_CLI_EXE $<TARGET_FILE:uavrelay_cli>)
set(UAVRELAY_SCENARIOS ${CMAKE_SOURCE_DIR}/scenarios)
set(UAVRELAY_FIXTURES ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
include(${CMAKE_CURRENT_SOURCE_DIR}/shell_cases.cmake)
file(GLOB UAVRELAY_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.cmake)
foreach(f ${UAVRELAY_CLI_TESTS})
  include(${f})
endforeach()

# pytest files, one CTest case per file: tests/python/test_<x>.py (the Python API: they import
# the package from the build tree and run the CLI, $UAVRELAY_CLI, to compare) as python_<x>,
# and tests/scripts/test_<x>.py (the figure scripts, on hand-made rows) as scripts_<x>.
if(UAVRELAY_BUILD_PYTHON)
  foreach(group python scripts)
    file(GLOB group_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${group}/test_*.py)
    foreach(test_file ${group_tests})
      get_filename_component(name ${test_file} NAME_WE)
      string(REGEX REPLACE "^test_" "" name ${name})
      add_test(NAME ${group}_${name}
               COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                       --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-${group}-${name} ${test_file})
      set_tests_properties(${group}_${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
        "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;UAVRELAY_CLI=$<TARGET_FILE:uavrelay_cli>;UAVRELAY_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
    endforeach()
  endforeach()
  # The quickstart example runs and writes its picture.
  add_test(NAME python_quickstart
           COMMAND ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/python/quickstart.py
                   ${CMAKE_CURRENT_BINARY_DIR}/python_quickstart.png)
  set_tests_properties(python_quickstart PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endif()

# `cmake --install` into a temporary prefix, and the README's C++ example built against it.
add_test(NAME install_tree
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_tree -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_tree.cmake)
set_tests_properties(install_tree PROPERTIES TIMEOUT 300)
