# A tiny downstream project built against an installed libcov (test install.downstream).
cmake_minimum_required(VERSION 3.22)
project(libcov_downstream LANGUAGES C CXX)

find_package(libcov 0.1 CONFIG REQUIRED COMPONENTS core io)
message(STATUS "libcov ${libcov_VERSION} from ${libcov_DIR}")

add_executable(downstream_core main.c)
set_target_properties(downstream_core PROPERTIES C_STANDARD 11)
target_link_libraries(downstream_core PRIVATE cov::core cov::io)

if(TARGET cov::lcmtypes_cpp AND TARGET cov::lcmtypes_c)
  add_executable(downstream_lcm main.cpp)
  set_target_properties(downstream_lcm PROPERTIES CXX_STANDARD 17)
  target_link_libraries(downstream_lcm PRIVATE cov::lcmtypes_cpp cov::lcmtypes_c)
endif()
