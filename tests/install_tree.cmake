# The install test: `cmake --install` into a fresh prefix, then the README's C++ example (its
# ```cpp and ```cmake blocks under "Using the library", verbatim) is configured with
# find_package(uavrelay) against that prefix alone, built, and run on the tiny example; its
# plan must pass the installed command-line tool's evaluator.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK=... [-DLAUNCHER=ccache] -P install_tree.cmake

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (exit ${rc}):\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

# The text of the first fenced block of `language` after `anchor` in `text`.
function(fenced_block text anchor language result)
  string(FIND "${text}" "${anchor}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "README.md has no \"${anchor}\"")
  endif()
  string(SUBSTRING "${text}" ${at} -1 text)
  set(fence "```${language}\n")
  string(FIND "${text}" "${fence}" begin)
  if(begin EQUAL -1)
    message(FATAL_ERROR "README.md has no ${language} block after \"${anchor}\"")
  endif()
  string(LENGTH "${fence}" fence_length)
  math(EXPR begin "${begin} + ${fence_length}")
  string(SUBSTRING "${text}" ${begin} -1 text)
  string(FIND "${text}" "```" end)
  string(SUBSTRING "${text}" 0 ${end} block)
  set(${result} "${block}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# What an installed tree must hold.
file(GLOB_RECURSE library ${prefix}/*/libuavrelay.a)
file(GLOB_RECURSE config ${prefix}/*/cmake/uavrelay/uavrelayConfig.cmake)
file(GLOB_RECURSE version ${prefix}/*/cmake/uavrelay/uavrelayConfigVersion.cmake)
file(GLOB_RECURSE targets ${prefix}/*/cmake/uavrelay/uavrelayTargets.cmake)
foreach(item library config version targets)
  if(NOT ${item})
    message(FATAL_ERROR "the installed tree has no ${item} file")
  endif()
endforeach()
foreach(file bin/uavrelay include/uavrelay/solve.hpp include/uavrelay/view.hpp include/uavrelay/scenario.hpp)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the installed tree has no ${file}")
  endif()
endforeach()

# The README's example, verbatim, as its own project.
file(READ ${SOURCE_DIR}/README.md readme)
fenced_block("${readme}" "## Using the library" cpp program)
fenced_block("${readme}" "## Using the library" cmake listing)
set(project ${WORK}/my_tool)
file(WRITE ${project}/my_tool.cpp "${program}")
file(WRITE ${project}/CMakeLists.txt
     "cmake_minimum_required(VERSION 3.16)\nproject(my_tool LANGUAGES CXX)\nset(CMAKE_CXX_STANDARD 17)\n${listing}")
set(configure_args -S ${project} -B ${project}/build -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
if(LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configuring the README example against the installed tree" ${CMAKE_COMMAND} ${configure_args})
run("building the README example" ${CMAKE_COMMAND} --build ${project}/build)

# Run it where s7.json is the tiny example (3 devices, a fraction of a second).
set(mission ${WORK}/mission)
file(MAKE_DIRECTORY ${mission})
configure_file(${SOURCE_DIR}/scenarios/example-tiny.json ${mission}/s7.json COPYONLY)
execute_process(COMMAND ${project}/build/my_tool WORKING_DIRECTORY ${mission}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "served 3 of 3")
  message(FATAL_ERROR "the README example exited ${rc}:\n${out}\n${err}")
endif()
run("the installed CLI's evaluator on the example's plan"
    ${prefix}/bin/uavrelay evaluate ${mission}/s7.json ${mission}/s7.hd.json)
if(NOT run_out MATCHES "^VALID plan")
  message(FATAL_ERROR "the README example's plan is not valid:\n${run_out}")
endif()
