# FindOpenCVCore.cmake — the three OpenCV 4.6 component packages Debian 12 ships
# without a CMake config (libopencv-{core,imgproc,imgcodecs}-dev).
#
# Provides: OpenCVCore_FOUND and imported target opencv::image
# (core + imgproc + imgcodecs).
find_path(OpenCVCore_INCLUDE_DIR NAMES opencv2/core.hpp PATH_SUFFIXES opencv4)
find_library(OpenCVCore_core_LIBRARY NAMES opencv_core)
find_library(OpenCVCore_imgproc_LIBRARY NAMES opencv_imgproc)
find_library(OpenCVCore_imgcodecs_LIBRARY NAMES opencv_imgcodecs)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVCore
  REQUIRED_VARS OpenCVCore_INCLUDE_DIR OpenCVCore_core_LIBRARY
                OpenCVCore_imgproc_LIBRARY OpenCVCore_imgcodecs_LIBRARY)

if(OpenCVCore_FOUND AND NOT TARGET opencv::image)
  add_library(opencv::image INTERFACE IMPORTED)
  set_target_properties(opencv::image PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OpenCVCore_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES
      "${OpenCVCore_imgcodecs_LIBRARY};${OpenCVCore_imgproc_LIBRARY};${OpenCVCore_core_LIBRARY}")
endif()
mark_as_advanced(OpenCVCore_INCLUDE_DIR OpenCVCore_core_LIBRARY
                 OpenCVCore_imgproc_LIBRARY OpenCVCore_imgcodecs_LIBRARY)
