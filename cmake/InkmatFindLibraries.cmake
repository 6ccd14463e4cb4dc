# FFTW 3, OpenCV's core and imgproc, and xxHash as imported targets fftw3::fftw3, opencv::core,
# opencv::imgproc, xxhash::xxhash. Used by the build and by the installed inkmatConfig.cmake (a static libinkmat
# links them). Debian ships no CMake config for FFTW 3's double library, and only the full
# libopencv-dev ships OpenCV's (it drags in every module); we need two, so both are found here.
find_path(FFTW3_INCLUDE_DIR fftw3.h REQUIRED)
find_library(FFTW3_LIBRARY fftw3 REQUIRED)
if(NOT TARGET fftw3::fftw3)
  add_library(fftw3::fftw3 UNKNOWN IMPORTED)
  set_target_properties(fftw3::fftw3 PROPERTIES IMPORTED_LOCATION "${FFTW3_LIBRARY}"
                                                INTERFACE_INCLUDE_DIRECTORIES "${FFTW3_INCLUDE_DIR}")
endif()
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  if(NOT TARGET opencv::${module})
    add_library(opencv::${module} UNKNOWN IMPORTED)
    set_target_properties(opencv::${module} PROPERTIES IMPORTED_LOCATION "${OPENCV_${module}_LIBRARY}"
                                                       INTERFACE_INCLUDE_DIRECTORIES "${OPENCV_INCLUDE_DIR}")
  endif()
endforeach()
find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)  # the cache's keys (core/cache.h); no CMake config in Debian
find_library(XXHASH_LIBRARY xxhash REQUIRED)
if(NOT TARGET xxhash::xxhash)
  add_library(xxhash::xxhash UNKNOWN IMPORTED)
  set_target_properties(xxhash::xxhash PROPERTIES IMPORTED_LOCATION "${XXHASH_LIBRARY}"
                                                  INTERFACE_INCLUDE_DIRECTORIES "${XXHASH_INCLUDE_DIR}")
endif()
