# Daemons: thin LCM shells over functional cores.
# common and wire first: the daemons link them.
set(_daemon_order common wire)
foreach(d ${_daemon_order})
  add_subdirectory(${d})
endforeach()
file(GLOB _daemon_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${_daemon_dirs})
  get_filename_component(n ${d} NAME)
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt AND NOT n IN_LIST _daemon_order)
    add_subdirectory(${d})
  endif()
endforeach()
