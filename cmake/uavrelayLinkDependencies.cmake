# SuiteSparse's LDL and AMD (Debian libsuitesparse-dev ships no CMake package) as imported
# targets, for the build (CMakeLists.txt) and for an installed tree (uavrelayConfig.cmake): the
# static library uavrelay links them privately, so a program linking uavrelay::uavrelay needs them.
foreach(_uavrelay_lib ldl amd)
  if(NOT TARGET uavrelay_deps::${_uavrelay_lib})
    string(TOUPPER ${_uavrelay_lib} _uavrelay_upper)
    find_library(SUITESPARSE_${_uavrelay_upper}_LIBRARY ${_uavrelay_lib})
    if(NOT SUITESPARSE_${_uavrelay_upper}_LIBRARY)
      message(FATAL_ERROR "uavrelay needs SuiteSparse's ${_uavrelay_lib} library (Debian: libsuitesparse-dev)")
    endif()
    add_library(uavrelay_deps::${_uavrelay_lib} UNKNOWN IMPORTED)
    set_target_properties(uavrelay_deps::${_uavrelay_lib} PROPERTIES
      IMPORTED_LOCATION ${SUITESPARSE_${_uavrelay_upper}_LIBRARY})
  endif()
endforeach()
