# Install and packaging tests (cmake/CovInstall.cmake):
#   install.downstream  cmake --install into a temporary prefix, then build and run a
#                       downstream project against it (find_package + pkg-config)
#   install.deb         cpack -G DEB, then check the package with dpkg-deb
# Both use the finished build tree: run them after the build (ctest does).
find_program(COV_BASH bash REQUIRED)
mark_as_advanced(COV_BASH)

add_test(NAME install.downstream
  COMMAND ${COV_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_downstream.sh
          ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/downstream
          ${CMAKE_CURRENT_BINARY_DIR}/downstream-work ${CMAKE_COMMAND} ${CMAKE_MAKE_PROGRAM})
set_tests_properties(install.downstream PROPERTIES TIMEOUT 60 LABELS install)
if(COV_SANITIZE)
  # the installed static libraries are instrumented: the downstream build must be too
  set_tests_properties(install.downstream PROPERTIES TIMEOUT 300 ENVIRONMENT
    "COV_DOWNSTREAM_FLAGS=-fsanitize=address,undefined -fno-sanitize=vptr")
endif()

set(COV_CPACK ${CMAKE_CPACK_COMMAND})
find_program(COV_DPKG_DEB dpkg-deb)
mark_as_advanced(COV_DPKG_DEB)
if(COV_CPACK AND COV_DPKG_DEB)
  add_test(NAME install.deb
    COMMAND ${COV_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_deb.sh
            ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/deb-work ${COV_CPACK})
  # instrumented (sanitizer) binaries are several times larger: cpack and
  # dpkg-shlibdeps take minutes on them
  if(COV_SANITIZE)
    set_tests_properties(install.deb PROPERTIES TIMEOUT 900 LABELS install)
  else()
    set_tests_properties(install.deb PROPERTIES TIMEOUT 120 LABELS install)
  endif()
else()
  message(STATUS "install.deb: skipped (needs cpack and dpkg-deb)")
endif()
