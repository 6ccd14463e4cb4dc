# FFTW 3, OpenCV's core and imgproc, and xxHash as imported targets fftw3::fftw3, opencv::core,
# opencv::imgproc, xxhash::xxhash. Used by the build and by the installed inkmatConfig.cmake (a
# static libinkmat links them). Debian ships no CMake config for FFTW 3's double library or
# xxHash, and only the full libopencv-dev ships OpenCV's (it drags in every module); we need
# two, so all are found here.

# TARGET, an imported library found by one of its headers and its name (further arguments go
# to find_path, e.g. PATH_SUFFIXES).
function(inkmat_import_library target header name)
  string(MAKE_C_IDENTIFIER "${target}" var)
  find_path(${var}_INCLUDE_DIR ${header} ${ARGN} REQUIRED)
  find_library(${var}_LIBRARY ${name} REQUIRED)
  if(NOT TARGET ${target})
    add_library(${target} UNKNOWN IMPORTED)
    set_target_properties(${target} PROPERTIES IMPORTED_LOCATION "${${var}_LIBRARY}"
                                               INTERFACE_INCLUDE_DIRECTORIES "${${var}_INCLUDE_DIR}")
  endif()
endfunction()

inkmat_import_library(fftw3::fftw3 fftw3.h fftw3)
inkmat_import_library(opencv::core opencv2/core.hpp opencv_core PATH_SUFFIXES opencv4)
inkmat_import_library(opencv::imgproc opencv2/core.hpp opencv_imgproc PATH_SUFFIXES opencv4)
inkmat_import_library(xxhash::xxhash xxhash.h xxhash)  # the cache's keys (core/cache.h)
