# FindLCM.cmake — locate LCM 1.3.1 as Debian 12 ships it.
#
# Debian's LCM has no CMake package, and its lcm.pc drags in glib headers, so we
# find the header, the library and the generator directly.
#
# Provides: LCM_FOUND, LCM_INCLUDE_DIR, LCM_LIBRARY, LCM_GEN_EXECUTABLE,
#           LCM_LOGGER_EXECUTABLE, LCM_LOGPLAYER_EXECUTABLE, imported target lcm::lcm.
find_path(LCM_INCLUDE_DIR NAMES lcm/lcm.h)
find_library(LCM_LIBRARY NAMES lcm)
find_program(LCM_GEN_EXECUTABLE NAMES lcm-gen)
find_program(LCM_LOGGER_EXECUTABLE NAMES lcm-logger)
find_program(LCM_LOGPLAYER_EXECUTABLE NAMES lcm-logplayer)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(LCM
  REQUIRED_VARS LCM_INCLUDE_DIR LCM_LIBRARY LCM_GEN_EXECUTABLE)

if(LCM_FOUND AND NOT TARGET lcm::lcm)
  add_library(lcm::lcm UNKNOWN IMPORTED)
  set_target_properties(lcm::lcm PROPERTIES
    IMPORTED_LOCATION "${LCM_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${LCM_INCLUDE_DIR}")
endif()
mark_as_advanced(LCM_INCLUDE_DIR LCM_LIBRARY LCM_GEN_EXECUTABLE)
