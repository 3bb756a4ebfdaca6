# LCM message types (package cov). One struct per file, and the file is named
# after the struct: lcmtypes/<name>.lcm holds `package cov; struct <name> {...}`.
# lcm-gen runs in ONE owning target (cov_lcmtypes_gen) so that parallel builds
# never race on the outputs, and the output folders are created first because
# lcm-gen 1.3.1 exits 0 without writing anything when they are missing. The C++
# headers are then hardened (cmake/LcmGenHarden.cmake: lcm-gen 1.3.1's string
# decode accepts a length below 1 and overflows on INT32_MIN).
file(GLOB COV_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
list(SORT COV_LCM_FILES)

set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(GEN_C_DIR ${GEN_DIR}/c)
set(GEN_CPP_DIR ${GEN_DIR}/cpp)
file(MAKE_DIRECTORY ${GEN_C_DIR} ${GEN_CPP_DIR}/cov)

set(GEN_C_SOURCES)
set(GEN_C_HEADERS)
set(GEN_CPP_HEADERS)
foreach(lcm ${COV_LCM_FILES})
  get_filename_component(name ${lcm} NAME_WE)
  list(APPEND GEN_C_SOURCES ${GEN_C_DIR}/cov_${name}.c)
  list(APPEND GEN_C_HEADERS ${GEN_C_DIR}/cov_${name}.h)
  list(APPEND GEN_CPP_HEADERS ${GEN_CPP_DIR}/cov/${name}.hpp)
endforeach()

add_custom_command(
  OUTPUT ${GEN_C_SOURCES} ${GEN_C_HEADERS} ${GEN_CPP_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_C_DIR} ${GEN_CPP_DIR}
  COMMAND ${LCM_GEN_EXECUTABLE} -c --c-cpath ${GEN_C_DIR} --c-hpath ${GEN_C_DIR}
          ${COV_LCM_FILES}
  COMMAND ${LCM_GEN_EXECUTABLE} -x --cpp-std c++11 --cpp-hpath ${GEN_CPP_DIR}
          ${COV_LCM_FILES}
  COMMAND ${CMAKE_COMMAND} -DGEN_CPP_DIR=${GEN_CPP_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/LcmGenHarden.cmake
  DEPENDS ${COV_LCM_FILES} ${PROJECT_SOURCE_DIR}/cmake/LcmGenHarden.cmake
  COMMENT "lcm-gen: ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm"
  VERBATIM)
add_custom_target(cov_lcmtypes_gen DEPENDS ${GEN_C_SOURCES} ${GEN_CPP_HEADERS})

# C bindings: a static library of the generated code (warnings off: not ours).
add_library(cov_lcmtypes_c STATIC ${GEN_C_SOURCES})
add_dependencies(cov_lcmtypes_c cov_lcmtypes_gen)
target_include_directories(cov_lcmtypes_c PUBLIC $<BUILD_INTERFACE:${GEN_C_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lcmtypes>)
target_link_libraries(cov_lcmtypes_c PUBLIC lcm::lcm)
# LCM 1.3.1's lcm_coretypes.h decodes a double by writing it through an int64_t*
# (__double_decode_array), which breaks C's aliasing rules: with strict aliasing
# GCC -O3 may keep a double's value from before the decode (covrender read every
# TRUTH position as 0). Every target that decodes LCM messages is built without
# that assumption, the generated C library included.
target_compile_options(cov_lcmtypes_c PRIVATE -w PUBLIC -fno-strict-aliasing)
add_library(cov::lcmtypes_c ALIAS cov_lcmtypes_c)

# C++ bindings: header only.
add_library(cov_lcmtypes_cpp INTERFACE)
add_dependencies(cov_lcmtypes_cpp cov_lcmtypes_gen)
target_include_directories(cov_lcmtypes_cpp SYSTEM INTERFACE $<BUILD_INTERFACE:${GEN_CPP_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lcmtypes>)
target_link_libraries(cov_lcmtypes_cpp INTERFACE lcm::lcm)
target_compile_options(cov_lcmtypes_cpp INTERFACE -fno-strict-aliasing)
add_library(cov::lcmtypes_cpp ALIAS cov_lcmtypes_cpp)

set(COV_LCM_FILES ${COV_LCM_FILES} PARENT_SCOPE)
