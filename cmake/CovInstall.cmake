# CovInstall.cmake — install rules, the exported CMake package (cov:: targets),
# pkg-config files, systemd units and the CPack .deb. Included at the end of the
# top-level CMakeLists.txt, when every target exists. See cmake/INSTALL.md.
#
# Layout (prefix P; the .deb uses P = /usr):
#   P/bin/                        covtool, covnav, covsim, covmap, covrender, ...
#   P/lib/<multiarch>/            libcov, libcov_io, libcov_lcmtypes_c.a
#   P/lib/<multiarch>/cmake/libcov/   libcovConfig.cmake, ...Version, ...Targets
#   P/lib/<multiarch>/pkgconfig/  libcov.pc, libcov-io.pc, libcov-lcmtypes.pc
#   P/include/libcov/*.h          the C core's public headers
#   P/include/lcmtypes/           generated cov_*.h (C) and cov/*.hpp (C++)
#   P/share/libcov/lcmtypes/*.lcm the message definitions
#   ETC/libcov/libcov.toml        ETC = /etc when P is /usr, else P/etc
#   ETC/default/libcov            environment of the units (LCM_DEFAULT_URL)
#   UNITDIR/cov*.service          UNITDIR = /lib/systemd/system when P is /usr,
#                                 else P/lib/systemd/system
# The last three are placed at install time (cmake/CovInstallFiles.cmake.in), so
# `cmake --install build --prefix X` puts them under X unless X is /usr.
include(CMakePackageConfigHelpers)

# Debian multiarch library dir for every prefix, not only /usr (GNUInstallDirs
# picks lib/<triplet> only for /usr): /usr/local/lib/<triplet> is on Debian's
# ld.so, pkg-config and find_package paths, and the .deb (prefix /usr) then
# gets /usr/lib/<triplet> whatever prefix the tree was configured with. Only the
# rules in this file use CMAKE_INSTALL_LIBDIR; the normal variable shadows the cache.
option(COV_MULTIARCH_LIBDIR "Install libraries to lib/<multiarch> on Debian" ON)
if(COV_MULTIARCH_LIBDIR AND CMAKE_LIBRARY_ARCHITECTURE AND CMAKE_INSTALL_LIBDIR STREQUAL "lib"
   AND EXISTS /etc/debian_version)
  set(CMAKE_INSTALL_LIBDIR lib/${CMAKE_LIBRARY_ARCHITECTURE})
endif()
set(COV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/libcov)
if(BUILD_SHARED_LIBS)
  set(COV_PKG_SHARED ON)
else()
  set(COV_PKG_SHARED OFF)
endif()

# ---- libraries and the export set ---------------------------------------------
set(_cov_export libcov libcov_io)
set_target_properties(libcov PROPERTIES EXPORT_NAME core)
set_target_properties(libcov_io PROPERTIES EXPORT_NAME io)
set(COV_PKG_HAS_LCMTYPES OFF)
if(TARGET cov_lcmtypes_c AND TARGET cov_lcmtypes_cpp)
  set(COV_PKG_HAS_LCMTYPES ON)
  set_target_properties(cov_lcmtypes_c PROPERTIES EXPORT_NAME lcmtypes_c)
  set_target_properties(cov_lcmtypes_cpp PROPERTIES EXPORT_NAME lcmtypes_cpp)
  list(APPEND _cov_export cov_lcmtypes_c cov_lcmtypes_cpp)
endif()

install(TARGETS ${_cov_export} EXPORT libcovTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(EXPORT libcovTargets
  NAMESPACE cov::
  FILE libcovTargets.cmake
  DESTINATION ${COV_INSTALL_CMAKEDIR})

configure_package_config_file(
  ${CMAKE_CURRENT_LIST_DIR}/libcovConfig.cmake.in
  ${CMAKE_BINARY_DIR}/pkg/libcovConfig.cmake
  INSTALL_DESTINATION ${COV_INSTALL_CMAKEDIR})
write_basic_package_version_file(
  ${CMAKE_BINARY_DIR}/pkg/libcovConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/pkg/libcovConfig.cmake
              ${CMAKE_BINARY_DIR}/pkg/libcovConfigVersion.cmake
        DESTINATION ${COV_INSTALL_CMAKEDIR})

# ---- headers and message definitions ------------------------------------------
install(DIRECTORY ${PROJECT_SOURCE_DIR}/libcov/include/libcov
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")

if(COV_PKG_HAS_LCMTYPES)
  # Exactly the headers of the current .lcm files (never stale generated ones).
  set(_cov_gen_h)
  set(_cov_gen_hpp)
  foreach(lcm ${COV_LCM_FILES})
    get_filename_component(name ${lcm} NAME_WE)
    list(APPEND _cov_gen_h ${CMAKE_BINARY_DIR}/lcmtypes/gen/c/cov_${name}.h)
    list(APPEND _cov_gen_hpp ${CMAKE_BINARY_DIR}/lcmtypes/gen/cpp/cov/${name}.hpp)
  endforeach()
  install(FILES ${_cov_gen_h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lcmtypes)
  install(FILES ${_cov_gen_hpp} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lcmtypes/cov)
  install(FILES ${COV_LCM_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/libcov/lcmtypes)
endif()

# ---- executables: found by $ORIGIN in a relocated shared install ---------------
# (Each program's install(TARGETS ... RUNTIME) lives in its own CMakeLists.txt.)
if(BUILD_SHARED_LIBS)
  foreach(exe covtool covnav covsim covmap covplan covmission covreplay covrender covimport)
    if(TARGET ${exe})
      set_target_properties(${exe} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
    endif()
  endforeach()
endif()

# ---- config, /etc/default/libcov, systemd units, pkg-config (install time) ------
set(COV_UNITS)
foreach(d covnav covmap covplan)
  if(TARGET ${d} AND EXISTS ${PROJECT_SOURCE_DIR}/daemons/systemd/${d}.service.in)
    list(APPEND COV_UNITS ${d})
  endif()
endforeach()
if(BUILD_SHARED_LIBS)
  set(COV_PC_ZLIB_PUBLIC "")
  set(COV_PC_ZLIB_PRIVATE "zlib, libzstd")
else()
  set(COV_PC_ZLIB_PUBLIC ", zlib, libzstd")   # a static libcov_io needs -lz -lzstd at link time
  set(COV_PC_ZLIB_PRIVATE "")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/CovInstallFiles.cmake.in
               ${CMAKE_BINARY_DIR}/pkg/CovInstallFiles.cmake @ONLY)
install(SCRIPT ${CMAKE_BINARY_DIR}/pkg/CovInstallFiles.cmake)

# ---- CPack: one .deb ----------------------------------------------------------
set(COV_DEB_MAINTAINER "libcov maintainers <libcov@localhost>"
    CACHE STRING "Maintainer field of the libcov .deb")
set(CPACK_PACKAGE_NAME libcov)
set(CPACK_PACKAGE_VENDOR "libcov")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "uncertainty-aware sidescan-sonar coverage for AUV seabed survey")
set(CPACK_PACKAGE_DESCRIPTION
    "libcov propagates an AUV's pose uncertainty through the sonar's lateral range
curve into a probabilistic coverage map. This package holds the C core library and
headers (with CMake and pkg-config files), the LCM message types and bindings, the
daemons covnav, covmap and covplan with systemd units, and the tools.")
set(CPACK_PACKAGE_CONTACT "${COV_DEB_MAINTAINER}")
set(CPACK_GENERATOR DEB)
set(CPACK_SOURCE_GENERATOR "")
# The install script places /etc and /lib/systemd paths itself: cpack must run
# it with CMAKE_INSTALL_PREFIX=/usr and DESTDIR=<staging>.
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_NAME libcov)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${COV_DEB_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)   # libcov_<version>-<release>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://example.invalid/libcov")
# Headers, CMake/pkg-config files and static libraries are in the package too:
# building against it needs the -dev packages of its link dependencies.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "liblcm-dev, zlib1g-dev, libzstd-dev, pkg-config, liblcm-bin")
find_program(COV_DPKG_SHLIBDEPS dpkg-shlibdeps)
mark_as_advanced(COV_DPKG_SHLIBDEPS)
if(COV_DPKG_SHLIBDEPS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)   # Depends: from the ELF files
else()
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
      "libc6, libstdc++6, zlib1g, libzstd1, liblcm1, libgeographiclib23, libtomlplusplus3")
  if(TARGET covrender)
    string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS
           ", libopencv-core406, libopencv-imgproc406, libopencv-imgcodecs406")
  endif()
endif()
if(BUILD_SHARED_LIBS)
  set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
endif()

# Control files: conffiles and the maintainer scripts (systemd reload/restart).
set(_cov_ctl ${CMAKE_BINARY_DIR}/pkg/debian)
file(MAKE_DIRECTORY ${_cov_ctl})
file(WRITE ${_cov_ctl}/conffiles "/etc/libcov/libcov.toml\n/etc/default/libcov\n")
string(REPLACE ";" " " _cov_units_sh "${COV_UNITS}")
file(WRITE ${_cov_ctl}/postinst "#!/bin/sh
# libcov postinst: make systemd see new or changed units; restart the running
# daemons on upgrade. Units are not enabled: systemctl enable --now covmap ...
set -e
if [ \"$1\" = configure ] && [ -d /run/systemd/system ]; then
  systemctl daemon-reload || true
  if [ -n \"$2\" ]; then
    for u in ${_cov_units_sh}; do systemctl try-restart \"$u.service\" || true; done
  fi
fi
exit 0
")
file(WRITE ${_cov_ctl}/prerm "#!/bin/sh
# libcov prerm: stop the daemons before their binaries go away.
set -e
if [ \"$1\" = remove ] && [ -d /run/systemd/system ]; then
  for u in ${_cov_units_sh}; do systemctl stop \"$u.service\" || true; done
fi
exit 0
")
file(WRITE ${_cov_ctl}/postrm "#!/bin/sh
# libcov postrm: forget removed units. /var/lib/libcov (covmap's checkpoint: survey
# data) is left in place even on purge.
set -e
if [ -d /run/systemd/system ]; then systemctl daemon-reload || true; fi
exit 0
")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    "${_cov_ctl}/conffiles;${_cov_ctl}/postinst;${_cov_ctl}/prerm;${_cov_ctl}/postrm")
if(BUILD_SHARED_LIBS)   # shared libraries in /usr/lib/<multiarch>: refresh ld.so's cache
  file(WRITE ${_cov_ctl}/triggers "activate-noawait ldconfig\n")
  list(APPEND CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${_cov_ctl}/triggers")
else()
  file(REMOVE ${_cov_ctl}/triggers)
endif()
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

# The binaries carry their compiled-in default config path (COV_DEFAULT_CONFIG,
# from CMAKE_INSTALL_FULL_SYSCONFDIR): a .deb should come from a tree configured
# with -DCMAKE_INSTALL_PREFIX=/usr so that it is /etc/libcov/libcov.toml. (The
# units pass --config explicitly either way.)
set(COV_CONFIGURED_PREFIX "${CMAKE_INSTALL_PREFIX}")
file(WRITE ${CMAKE_BINARY_DIR}/pkg/CPackProjectConfig.cmake "
if(CPACK_GENERATOR STREQUAL \"DEB\" AND NOT \"${COV_CONFIGURED_PREFIX}\" STREQUAL \"/usr\")
  message(WARNING \"libcov: this tree was configured with CMAKE_INSTALL_PREFIX=${COV_CONFIGURED_PREFIX}; \"
    \"the packaged programs' built-in default config is ${CMAKE_INSTALL_FULL_SYSCONFDIR}/libcov/libcov.toml \"
    \"(the systemd units pass --config /etc/libcov/libcov.toml). Configure with \"
    \"-DCMAKE_INSTALL_PREFIX=/usr for a release .deb.\")
endif()
")
set(CPACK_PROJECT_CONFIG_FILE ${CMAKE_BINARY_DIR}/pkg/CPackProjectConfig.cmake)
include(CPack)
