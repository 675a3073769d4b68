# OpenCV core/imgproc/imgcodecs/videoio from Debian's split packages, which ship no CMake config
# (that comes only with the much larger libopencv-dev): target OpenCV::Imaging.
find_path(OpenCVImaging_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
foreach(m core imgproc imgcodecs videoio)
  find_library(OpenCVImaging_${m}_LIBRARY opencv_${m})
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCVImaging REQUIRED_VARS OpenCVImaging_INCLUDE_DIR
  OpenCVImaging_core_LIBRARY OpenCVImaging_imgproc_LIBRARY OpenCVImaging_imgcodecs_LIBRARY
  OpenCVImaging_videoio_LIBRARY)
if(OpenCVImaging_FOUND AND NOT TARGET OpenCV::Imaging)
  add_library(OpenCV::Imaging INTERFACE IMPORTED)
  set_target_properties(OpenCV::Imaging PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${OpenCVImaging_INCLUDE_DIR}
    INTERFACE_LINK_LIBRARIES "${OpenCVImaging_videoio_LIBRARY};${OpenCVImaging_imgcodecs_LIBRARY};${OpenCVImaging_imgproc_LIBRARY};${OpenCVImaging_core_LIBRARY}")
endif()
mark_as_advanced(OpenCVImaging_INCLUDE_DIR)
