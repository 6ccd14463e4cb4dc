cmake_minimum_required(VERSION 3.20)
project(inkmat VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(INKMAT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (test configuration)" OFF)
option(INKMAT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(INKMAT_BUILD_BENCH "Build the Google Benchmark programs" ON)

# Warnings as an interface target so that every inkmat target gets the same set.
add_library(inkmat_warnings INTERFACE)
target_compile_options(inkmat_warnings INTERFACE -Wall -Wextra -Wpedantic -Wdouble-promotion -Wshadow)

add_library(inkmat_sanitizers INTERFACE)
if(INKMAT_SANITIZE)
  target_compile_options(inkmat_sanitizers INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(inkmat_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# OpenImageIO (image files): Debian's OpenImageIOConfig.cmake fails unless openimageio-tools
# (which pulls in Qt) is installed too, as it checks for /usr/bin/oiiotool & co. So, found directly.
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
add_library(OpenImageIO::OpenImageIO UNKNOWN IMPORTED)
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES IMPORTED_LOCATION "${OIIO_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${OIIO_INCLUDE_DIR}" INTERFACE_LINK_LIBRARIES "${OIIO_UTIL_LIBRARY}")
find_package(embree 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_path(FFTW3_INCLUDE_DIR fftw3.h REQUIRED)
find_library(FFTW3_LIBRARY fftw3 REQUIRED)
add_library(fftw3::fftw3 UNKNOWN IMPORTED)
set_target_properties(fftw3::fftw3 PROPERTIES IMPORTED_LOCATION "${FFTW3_LIBRARY}"
                                              INTERFACE_INCLUDE_DIRECTORIES "${FFTW3_INCLUDE_DIR}")

# Debian splits OpenCV into per-module packages; only the full libopencv-dev ships the CMake
# config, and it drags in every module. We need two, so we find them directly.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  add_library(opencv::${module} UNKNOWN IMPORTED)
  set_target_properties(opencv::${module} PROPERTIES IMPORTED_LOCATION "${OPENCV_${module}_LIBRARY}"
                                                     INTERFACE_INCLUDE_DIRECTORIES "${OPENCV_INCLUDE_DIR}")
endforeach()

# The library, folder by folder in pipeline order (see docs/ARCHITECTURE.md).
add_library(inkmat STATIC
  # core: images, maths, errors, parallel-for, progress, JSON reading
  src/inkmat/core/error.cpp
  src/inkmat/core/image.cpp
  src/inkmat/core/image_io.cpp
  src/inkmat/core/parallel.cpp
  src/inkmat/core/progress.cpp
  src/inkmat/core/json_reader.cpp
  src/inkmat/core/fftw_lock.cpp
  src/inkmat/core/quadrature.cpp
  # 1. scene: the JSON scene and what it names
  src/inkmat/scene/geometry.cpp
  src/inkmat/scene/mesh.cpp
  src/inkmat/scene/builtin_meshes.cpp
  src/inkmat/scene/camera.cpp
  src/inkmat/scene/environment.cpp
  src/inkmat/scene/scene_reader.cpp
  src/inkmat/scene/default_scene.cpp
  # materials: BRDF, normal maps, procedural maps, presets
  src/inkmat/material/lafortune.cpp
  src/inkmat/material/merl_fits.cpp
  src/inkmat/material/procedural.cpp
  src/inkmat/material/presets.cpp
  # 2. render: single-pass ray tracer → G-buffer and the maps of §4.1
  src/inkmat/render/env_lighting.cpp
  src/inkmat/render/renderer.cpp
  src/inkmat/render/gbuffer_io.cpp
  # 3. abstraction: the tone, gloss and texture parameters of §4 (the paper's contribution)
  src/inkmat/abstraction/spherical_harmonics.cpp
  src/inkmat/abstraction/gloss.cpp
  src/inkmat/abstraction/texture.cpp
  src/inkmat/abstraction/abstraction.cpp
  src/inkmat/abstraction/abstraction_io.cpp
  # 4. ink: the pen-and-ink engine of §5
  src/inkmat/ink/stipple.cpp
  src/inkmat/ink/quality.cpp
  src/inkmat/ink/gloss_swap.cpp
  src/inkmat/ink/highlight.cpp
  src/inkmat/ink/warp.cpp
  src/inkmat/ink/prototype_lines.cpp
  src/inkmat/ink/sketchy.cpp
  src/inkmat/ink/hatch.cpp
  src/inkmat/ink/direction_field.cpp
  src/inkmat/ink/flow_hatch.cpp
  src/inkmat/ink/hatch_quality.cpp
  src/inkmat/ink/highlight_quality.cpp
  src/inkmat/ink/style.cpp
  src/inkmat/ink/engine.cpp
  src/inkmat/ink/evaluate.cpp
  # output: pictures (plots, figure sheets) through cairo
  src/inkmat/output/plot.cpp
  src/inkmat/output/abstraction_figures.cpp
  src/inkmat/output/drawing_writer.cpp
  src/inkmat/output/ink_figures.cpp
  # 6. gallery: every material and the paper's figures as a web page
  src/inkmat/gallery/gallery.cpp
  src/inkmat/gallery/gallery_pages.cpp
  src/inkmat/gallery/highlight_series.cpp
)
add_library(inkmat::inkmat ALIAS inkmat)
target_include_directories(inkmat PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(inkmat PUBLIC INKMAT_VERSION="${PROJECT_VERSION}")
target_link_libraries(inkmat
  PUBLIC inkmat_warnings inkmat_sanitizers Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE OpenImageIO::OpenImageIO fftw3::fftw3 PkgConfig::CAIRO embree tinyobjloader::tinyobjloader opencv::imgproc opencv::core)

add_executable(inkmat_cli apps/inkmat/main.cpp apps/inkmat/draw_commands.cpp apps/inkmat/eval_command.cpp apps/inkmat/materials_command.cpp apps/inkmat/gallery_command.cpp apps/inkmat/tone_command.cpp)
set_target_properties(inkmat_cli PROPERTIES OUTPUT_NAME inkmat)
target_link_libraries(inkmat_cli PRIVATE inkmat::inkmat CLI11::CLI11)

if(INKMAT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_executable(inkmat_tests
    tests/test_support.cpp
    tests/core_test.cpp
    tests/image_io_test.cpp
    tests/geometry_test.cpp
    tests/mesh_test.cpp
    tests/builtin_meshes_test.cpp
    tests/environment_test.cpp
    tests/lafortune_test.cpp
    tests/scene_reader_test.cpp
    tests/bad_scene_test.cpp
    tests/env_lighting_test.cpp
    tests/renderer_test.cpp
    tests/cli_test.cpp
    tests/spherical_harmonics_test.cpp
    tests/gloss_test.cpp
    tests/texture_test.cpp
    tests/plot_test.cpp
    tests/abstraction_test.cpp
    tests/stipple_test.cpp
    tests/drawing_writer_test.cpp
    tests/gloss_swap_test.cpp
    tests/prototype_lines_test.cpp
    tests/sketchy_test.cpp
    tests/hatch_test.cpp
    tests/flow_hatch_test.cpp
    tests/hatch_quality_test.cpp
    tests/highlight_test.cpp
    tests/tone_command_test.cpp
    tests/procedural_grain_test.cpp
    tests/procedural_weave_test.cpp
    tests/engine_test.cpp
    tests/material_library_test.cpp
    tests/material_ordering_test.cpp
    tests/gallery_test.cpp
  )
  target_link_libraries(inkmat_tests PRIVATE inkmat::inkmat GTest::gtest GTest::gtest_main opencv::imgproc opencv::core OpenImageIO::OpenImageIO)
  target_compile_definitions(inkmat_tests PRIVATE
    INKMAT_SHARED_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../shared/data"
    INKMAT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data"
    INKMAT_CLI="$<TARGET_FILE:inkmat_cli>")
  add_dependencies(inkmat_tests inkmat_cli)
  include(GoogleTest)
  gtest_discover_tests(inkmat_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  # The gallery's pages in headless Chromium: every image loads.
  add_test(NAME GalleryInChromium.EveryImageLoads
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/gallery_browser_test.sh $<TARGET_FILE:inkmat_cli>)
  set_tests_properties(GalleryInChromium.EveryImageLoads PROPERTIES TIMEOUT 900)
endif()

if(INKMAT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(inkmat_bench bench/render_bench.cpp bench/analysis_bench.cpp bench/stipple_bench.cpp bench/hatch_bench.cpp bench/flow_hatch_bench.cpp bench/engine_bench.cpp bench/image_io_bench.cpp)
  target_link_libraries(inkmat_bench PRIVATE inkmat::inkmat benchmark::benchmark)
  target_compile_definitions(inkmat_bench PRIVATE INKMAT_SHARED_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../shared/data")
endif()
