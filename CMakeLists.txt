cmake_minimum_required(VERSION 3.20)
project(inkmat VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(INKMAT_SHARED "Build the installed library, libinkmat, shared (with a SONAME) rather than static" OFF)
option(INKMAT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (test configuration)" OFF)
option(INKMAT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(INKMAT_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(INKMAT_FUZZ "Build the libFuzzer targets of tests/fuzz with clang, everything instrumented (make fuzz)" OFF)
include(GNUInstallDirs)
option(INKMAT_PYTHON "Build the Python module (pybind11; python/README.md)" ON)
if(INKMAT_SHARED OR (INKMAT_PYTHON AND NOT INKMAT_SANITIZE AND NOT INKMAT_FUZZ))
  # The stages are linked into a shared object (libinkmat.so, the Python module): position-
  # independent code (their thread_local variables need it).
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
if(INKMAT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "INKMAT_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(INKMAT_SANITIZE ON)
endif()

# Warnings and sanitizers: PRIVATE to each of our targets (inkmat_defaults below), so that a
# project linking inkmat does not inherit them.
set(INKMAT_WARNINGS -Wall -Wextra -Wpedantic -Wdouble-promotion -Wshadow)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # clang's -Wdouble-promotion also flags exact float -> double conversions in initialisations
  # and returns (57 of them in the fuzz build), which gcc's, the builds of record, accepts.
  set(INKMAT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)
endif()
set(INKMAT_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
function(inkmat_defaults target)
  target_compile_options(${target} PRIVATE ${INKMAT_WARNINGS})
  if(INKMAT_SANITIZE)
    target_compile_options(${target} PRIVATE ${INKMAT_SANITIZER_FLAGS})
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "EXECUTABLE")  # the runtime's start options (why: in the file)
      target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/cmake/sanitizer_default_options.cpp)
    endif()
  endif()
  if(INKMAT_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)  # coverage for libFuzzer
  endif()
endfunction()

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
find_package(assimp 5 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256 of a batch's outputs (apps/inkmat/batch_command.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)  # charts; needs plplot-driver-cairo at run time
# FFTW and two OpenCV modules, found directly (why: in the file); the installed package's
# config finds them the same way.
include(cmake/InkmatFindLibraries.cmake)

# The library: one target per pipeline stage, each linking only the stage before it, so that
# the link graph is the pipeline (docs/ARCHITECTURE.md):
#   inkmat_core <- inkmat_scene <- inkmat_render <- inkmat_abstraction <- inkmat_ink <- inkmat_output
# and the umbrella inkmat::inkmat on top. A back-edge is a build error: each stage's headers are
# reachable only through an include root of its own (a link to src/inkmat/<folder>), which a
# target sees only for itself and the stages it links, so including a later stage's header
# fails to compile.
function(inkmat_stage target)
  cmake_parse_arguments(STAGE "" "" "FOLDERS;SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${target} STATIC ${STAGE_SOURCES})
  set(root ${CMAKE_CURRENT_BINARY_DIR}/include/${target})
  foreach(folder ${STAGE_FOLDERS})
    file(MAKE_DIRECTORY ${root}/inkmat)
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/src/inkmat/${folder} ${root}/inkmat/${folder} SYMBOLIC)
  endforeach()
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>)
  target_link_libraries(${target} PUBLIC ${STAGE_PUBLIC} PRIVATE ${STAGE_PRIVATE})
  inkmat_defaults(${target})
endfunction()

# core: images and their IO, bilinear sampling, FFT, maths, polylines, rasterisers, blur, errors, parallel-for, progress, JSON
inkmat_stage(inkmat_core FOLDERS core
  SOURCES
    src/inkmat/core/error.cpp
    src/inkmat/core/image.cpp
    src/inkmat/core/image_io.cpp
    src/inkmat/core/parallel.cpp
    src/inkmat/core/progress.cpp
    src/inkmat/core/json_reader.cpp
    src/inkmat/core/input_file.cpp
    src/inkmat/core/interrupt.cpp
    src/inkmat/core/fft.cpp
    src/inkmat/core/settings_table.cpp
    src/inkmat/core/quadrature.cpp
    src/inkmat/core/polyline.cpp
    src/inkmat/core/raster.cpp
    src/inkmat/core/blur.cpp
    src/inkmat/core/budget.cpp
    src/inkmat/core/install_paths.cpp
    src/inkmat/core/cache.cpp
  PUBLIC Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb opencv::imgproc opencv::core fftw3::fftw3 xxhash::xxhash ${CMAKE_DL_LIBS})
target_compile_definitions(inkmat_core PUBLIC INKMAT_VERSION="${PROJECT_VERSION}")
# The installation's helper folder (core/install_paths.h), on the one file that reads it, so
# that installing to another prefix recompiles that file alone.
set_source_files_properties(src/inkmat/core/install_paths.cpp PROPERTIES
                            COMPILE_DEFINITIONS INKMAT_INSTALL_HELPER_DIR="${CMAKE_INSTALL_FULL_LIBEXECDIR}/inkmat")

# The image codec (core/image_codec.h): OpenImageIO behind dlopen, loaded by core/image_io.cpp
# on the first image read or written, so that only programs that touch an image file load its
# ~260 shared libraries (~0.35 s and ~75 MB a process). It uses no inkmat symbol.
add_library(inkmat_image_codec MODULE src/inkmat/core/image_codec_oiio.cpp)
target_include_directories(inkmat_image_codec PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include/inkmat_core)
target_link_libraries(inkmat_image_codec PRIVATE OpenImageIO::OpenImageIO)
if(NOT INKMAT_FUZZ)  # clang leaves the sanitizer runtime to the executable
  target_link_options(inkmat_image_codec PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(inkmat_image_codec PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                                    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
inkmat_defaults(inkmat_image_codec)
if(INKMAT_SANITIZE)  # a sanitizer's report from inside a decode must reach stderr
  target_compile_definitions(inkmat_image_codec PRIVATE INKMAT_KEEP_STDERR)
endif()
add_dependencies(inkmat_core inkmat_image_codec)
target_compile_definitions(inkmat_core PRIVATE INKMAT_CODEC_DIR="$<TARGET_FILE_DIR:inkmat_image_codec>")

# 1. scene: the JSON scene and what it names; materials: BRDF, normal maps, procedural maps, presets
inkmat_stage(inkmat_scene FOLDERS scene material
  SOURCES
    src/inkmat/scene/geometry.cpp
    src/inkmat/scene/mesh.cpp
    src/inkmat/scene/mesh_import.cpp
    src/inkmat/scene/obj_reader.cpp
    src/inkmat/scene/mesh_isolation.cpp
    src/inkmat/scene/mesh_materials.cpp
    src/inkmat/scene/builtin_meshes.cpp
    src/inkmat/scene/camera.cpp
    src/inkmat/scene/environment.cpp
    src/inkmat/scene/analysis_settings.cpp
    src/inkmat/scene/scene_reader.cpp
    src/inkmat/scene/default_scene.cpp
    src/inkmat/material/lafortune.cpp
    src/inkmat/material/merl_fits.cpp
    src/inkmat/material/procedural.cpp
    src/inkmat/material/presets.cpp
  PUBLIC inkmat_core
  PRIVATE embree assimp::assimp)

# 2. render: single-pass ray tracer -> G-buffer and the maps of §4.1
inkmat_stage(inkmat_render FOLDERS render
  SOURCES
    src/inkmat/render/env_lighting.cpp
    src/inkmat/render/renderer.cpp
    src/inkmat/render/gbuffer_io.cpp
  PUBLIC inkmat_scene
  PRIVATE embree)

# 3. abstraction: the tone, gloss and texture parameters of §4 (the paper's contribution)
inkmat_stage(inkmat_abstraction FOLDERS abstraction
  SOURCES
    src/inkmat/abstraction/spherical_harmonics.cpp
    src/inkmat/abstraction/gloss.cpp
    src/inkmat/abstraction/texture.cpp
    src/inkmat/abstraction/analyze.cpp
    src/inkmat/abstraction/abstraction_io.cpp
  PUBLIC inkmat_render
  PRIVATE opencv::imgproc opencv::core)

# 4. ink: the pen-and-ink engine of §5
inkmat_stage(inkmat_ink FOLDERS ink
  SOURCES
    src/inkmat/ink/stipple.cpp
    src/inkmat/ink/gloss_swap.cpp
    src/inkmat/ink/highlight.cpp
    src/inkmat/ink/warp.cpp
    src/inkmat/ink/prototype_lines.cpp
    src/inkmat/ink/sketchy.cpp
    src/inkmat/ink/hatch.cpp
    src/inkmat/ink/direction_field.cpp
    src/inkmat/ink/flow_hatch.cpp
    src/inkmat/ink/style.cpp
    src/inkmat/ink/drawing.cpp
    src/inkmat/ink/texture_distance.cpp
    src/inkmat/ink/engine.cpp
  PUBLIC inkmat_abstraction
  PRIVATE opencv::imgproc opencv::core)

# 5. output: the drawing as SVG, PDF and PNG through cairo; in plotting order, as G-code and HPGL
inkmat_stage(inkmat_output FOLDERS output
  SOURCES src/inkmat/output/drawing_writer.cpp src/inkmat/output/plot_paths.cpp src/inkmat/output/plot.cpp
  PUBLIC inkmat_ink
  PRIVATE PkgConfig::CAIRO)

# Every stage, and pipeline.h, which runs them in order: what the CLI, the tests and the
# benchmarks link.
inkmat_stage(inkmat_pipeline FOLDERS pipeline
  SOURCES src/inkmat/pipeline/pipeline.cpp
  PUBLIC inkmat_output)

# The library others build on: include/inkmat/inkmat.h over the pipeline, installed with
# find_package(inkmat) and pkg-config files (cmake/InkmatInstall.cmake). Static by default;
# shared with INKMAT_SHARED, exporting the public API's symbols alone (the stages' are local).
if(INKMAT_SHARED)
  add_library(inkmat SHARED src/inkmat/api/inkmat_api.cpp)
  set_target_properties(inkmat PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(inkmat PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
else()
  add_library(inkmat STATIC src/inkmat/api/inkmat_api.cpp)
endif()
add_library(inkmat::inkmat ALIAS inkmat)
# The SONAME: libinkmat.so.MAJOR.MINOR while the major version is 0 (a minor release may change
# the API), libinkmat.so.MAJOR from 1.0.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(INKMAT_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(INKMAT_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
set_target_properties(inkmat PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${INKMAT_SOVERSION})
target_include_directories(inkmat PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(inkmat PUBLIC cxx_std_17)
target_link_libraries(inkmat PRIVATE inkmat_pipeline)
inkmat_defaults(inkmat)

# Reports, outside the pipeline: charts and figure sheets, the gallery, the quality measures of
# `inkmat eval`. Linked by the CLI, the tests and the benchmarks; nothing in the pipeline links it.
inkmat_stage(inkmat_reports FOLDERS reports
  SOURCES
    src/inkmat/reports/plot.cpp
    src/inkmat/reports/abstraction_figures.cpp
    src/inkmat/reports/ink_figures.cpp
    src/inkmat/reports/quality.cpp
    src/inkmat/reports/hatch_quality.cpp
    src/inkmat/reports/highlight_quality.cpp
    src/inkmat/reports/evaluate.cpp
    src/inkmat/reports/gallery.cpp
    src/inkmat/reports/gallery_pages.cpp
    src/inkmat/reports/highlight_series.cpp
  PUBLIC inkmat_pipeline
  PRIVATE PkgConfig::CAIRO PkgConfig::PLPLOT opencv::imgproc opencv::core)

# The model reader program, which load_mesh runs so that a fault of Assimp's ends there
# (scene/mesh_isolation.cpp); every program that may read a model depends on it.
add_executable(inkmat_mesh_reader apps/mesh_reader/main.cpp)
target_link_libraries(inkmat_mesh_reader PRIVATE inkmat_scene)
inkmat_defaults(inkmat_mesh_reader)
target_compile_definitions(inkmat_scene PRIVATE INKMAT_MESH_READER="$<TARGET_FILE:inkmat_mesh_reader>")

add_executable(inkmat_cli apps/inkmat/main.cpp apps/inkmat/draw_commands.cpp apps/inkmat/eval_command.cpp apps/inkmat/materials_command.cpp apps/inkmat/gallery_command.cpp apps/inkmat/tone_command.cpp apps/inkmat/schema_command.cpp apps/inkmat/batch_command.cpp)
set_target_properties(inkmat_cli PROPERTIES OUTPUT_NAME inkmat)
target_link_libraries(inkmat_cli PRIVATE inkmat_reports CLI11::CLI11 OpenSSL::Crypto)
inkmat_defaults(inkmat_cli)
add_dependencies(inkmat_cli inkmat_mesh_reader)
add_dependencies(inkmat inkmat_mesh_reader)

include(cmake/InkmatInstall.cmake)

if(INKMAT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_executable(inkmat_tests
    tests/test_support.cpp
    tests/core_test.cpp
    tests/fft_test.cpp
    tests/sampling_test.cpp
    tests/settings_table_test.cpp
    tests/geometry_test.cpp
    tests/mesh_test.cpp tests/mesh_import_test.cpp tests/scene_materials_test.cpp
    tests/builtin_meshes_test.cpp
    tests/environment_test.cpp
    tests/lafortune_test.cpp
    tests/scene_reader_test.cpp
    tests/bad_scene_test.cpp
    tests/hostile_input_test.cpp
    tests/budget_test.cpp
    tests/api_test.cpp
    tests/cache_test.cpp
    tests/env_lighting_test.cpp
    tests/renderer_test.cpp
    tests/cli_test.cpp
    tests/spherical_harmonics_test.cpp
    tests/gloss_test.cpp
    tests/texture_test.cpp
    tests/plot_test.cpp
    tests/abstraction_test.cpp
    tests/stipple_test.cpp
    tests/texture_distance_test.cpp
    tests/drawing_writer_test.cpp
    tests/plot_paths_test.cpp
    tests/plot_output_test.cpp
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
    tests/regression_test.cpp
  )
  target_link_libraries(inkmat_tests PRIVATE inkmat inkmat_reports TBB::tbb GTest::gtest GTest::gtest_main opencv::imgproc opencv::core)
  target_compile_definitions(inkmat_tests PRIVATE
    INKMAT_SHARED_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../shared/data"
    INKMAT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data"
    INKMAT_REGRESSION_CASES="${CMAKE_CURRENT_SOURCE_DIR}/tests/regression"
    INKMAT_CLI="$<TARGET_FILE:inkmat_cli>")
  add_dependencies(inkmat_tests inkmat_cli)
  inkmat_defaults(inkmat_tests)
  add_dependencies(inkmat_tests inkmat_mesh_reader)
  include(cmake/InkmatTestSuites.cmake)
  inkmat_add_test_suites(inkmat_tests TIMEOUT 900)
  # The image IO tests write their fixtures with OpenImageIO itself (tiled, mip-mapped files):
  # a program of their own, so that the others do not load it.
  add_executable(inkmat_image_tests tests/test_support.cpp tests/image_io_test.cpp)
  target_link_libraries(inkmat_image_tests PRIVATE inkmat_reports GTest::gtest GTest::gtest_main OpenImageIO::OpenImageIO)
  target_compile_definitions(inkmat_image_tests PRIVATE
    INKMAT_SHARED_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../shared/data"
    INKMAT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data"
    INKMAT_REGRESSION_CASES="${CMAKE_CURRENT_SOURCE_DIR}/tests/regression"
    INKMAT_CLI="$<TARGET_FILE:inkmat_cli>")
  inkmat_defaults(inkmat_image_tests)
  inkmat_add_test_suites(inkmat_image_tests TIMEOUT 900)
  # The stage graph is enforced by the build: a stage that includes a later stage's header does
  # not compile. Probes, built only by these tests: two back-edges must fail, with the header
  # not found; a forward edge with the same set-up must build.
  foreach(probe ink_includes_output:inkmat_ink abstraction_includes_ink:inkmat_abstraction ink_includes_abstraction:inkmat_ink)
    string(REPLACE ":" ";" probe ${probe})
    list(GET probe 0 name)
    list(GET probe 1 stage)
    add_library(stage_probe_${name} OBJECT EXCLUDE_FROM_ALL tests/stage_graph/${name}.cpp)
    target_link_libraries(stage_probe_${name} PRIVATE ${stage})
    add_test(NAME StageGraph.${name}
             COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target stage_probe_${name})
  endforeach()
  set_tests_properties(StageGraph.ink_includes_output PROPERTIES PASS_REGULAR_EXPRESSION "inkmat/output/drawing_writer.h: No such file")
  set_tests_properties(StageGraph.abstraction_includes_ink PROPERTIES PASS_REGULAR_EXPRESSION "inkmat/ink/drawing.h: No such file")
  # One build of the tree at a time; other tests run beside them.
  set_tests_properties(StageGraph.ink_includes_output StageGraph.abstraction_includes_ink StageGraph.ink_includes_abstraction
                       PROPERTIES RESOURCE_LOCK build_tree)
  # The installation as a user gets it (tests/install/install_test.sh): a prefix with the
  # examples built out of tree against it, a shared build, the Debian package. Not under the
  # sanitizers: a program of anyone's does not link their runtime.
  if(NOT INKMAT_SANITIZE)
    add_test(NAME Install.PrefixAndExamples COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/install_test.sh static ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
    add_test(NAME Install.SharedLibrary COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/install_test.sh shared ${PROJECT_SOURCE_DIR})
    add_test(NAME Install.DebianPackage COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/install_test.sh package ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
    set_tests_properties(Install.PrefixAndExamples Install.SharedLibrary Install.DebianPackage PROPERTIES TIMEOUT 1500)
  endif()
  # `inkmat batch`: whole against sharded through GNU parallel, resume after a kill, bad manifests.
  add_test(NAME Batch.ShardsResumeAndBadManifests COMMAND bash ${PROJECT_SOURCE_DIR}/tests/batch/batch_test.sh $<TARGET_FILE:inkmat_cli>)
  set_tests_properties(Batch.ShardsResumeAndBadManifests PROPERTIES TIMEOUT 900)
  # The gallery's pages in headless Chromium: every image loads.
  add_test(NAME GalleryInChromium.EveryImageLoads
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/gallery_browser_test.sh $<TARGET_FILE:inkmat_cli>)
  set_tests_properties(GalleryInChromium.EveryImageLoads PROPERTIES TIMEOUT 900)
endif()

# libFuzzer targets (tests/fuzz/README.md; `make fuzz` builds them, `make fuzz-run` runs each
# over its corpus).
if(INKMAT_FUZZ)
  add_library(inkmat_fuzz_support STATIC tests/fuzz/fuzz_support.cpp)
  target_link_libraries(inkmat_fuzz_support PUBLIC inkmat_core)
  inkmat_defaults(inkmat_fuzz_support)
  set(fuzz_targets)
  foreach(spec scene:fuzz_scene:inkmat_pipeline abstraction:fuzz_abstraction:inkmat_pipeline settings:fuzz_settings:inkmat_output
               mesh:fuzz_mesh:inkmat_scene png:fuzz_image:inkmat_core jpeg:fuzz_image:inkmat_core
               exr:fuzz_image:inkmat_core hdr:fuzz_image:inkmat_core)
    string(REPLACE ":" ";" spec ${spec})
    list(GET spec 0 name)
    list(GET spec 1 source)
    list(GET spec 2 stage)
    add_executable(fuzz_${name} tests/fuzz/${source}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE inkmat_fuzz_support ${stage})
    inkmat_defaults(fuzz_${name})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    list(APPEND fuzz_targets fuzz_${name})
  endforeach()
  target_compile_definitions(fuzz_png PRIVATE INKMAT_FUZZ_EXTENSION="png")
  target_compile_definitions(fuzz_jpeg PRIVATE INKMAT_FUZZ_EXTENSION="jpg")
  target_compile_definitions(fuzz_exr PRIVATE INKMAT_FUZZ_EXTENSION="exr")
  target_compile_definitions(fuzz_hdr PRIVATE INKMAT_FUZZ_EXTENSION="hdr")
  add_custom_target(fuzz_targets DEPENDS ${fuzz_targets} inkmat_image_codec)
endif()

if(INKMAT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(inkmat_bench bench/render_bench.cpp bench/analysis_bench.cpp bench/stipple_bench.cpp bench/hatch_bench.cpp bench/flow_hatch_bench.cpp bench/engine_bench.cpp bench/image_io_bench.cpp bench/plot_output_bench.cpp bench/plot_paths_bench.cpp bench/model_bench.cpp)
  target_link_libraries(inkmat_bench PRIVATE inkmat_reports benchmark::benchmark)
  inkmat_defaults(inkmat_bench)
  add_dependencies(inkmat_bench inkmat_mesh_reader)
  target_compile_definitions(inkmat_bench PRIVATE INKMAT_SHARED_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../shared/data")
endif()

# The Python module (python/README.md; `make python`): `import inkmat`, over the public API.
# Debian's interpreter, whatever else is first on the PATH (pyenv), since Debian's pybind11
# and NumPy are installed for it.
if(INKMAT_PYTHON AND NOT INKMAT_SANITIZE)  # (a sanitized module does not load in Debian's Python)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module REQUIRED)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  include(cmake/InkmatPython.cmake)
  if(INKMAT_BUILD_TESTS)  # the module's tests and the notebook-style example (tests/python)
    add_test(NAME Python.Bindings COMMAND bash ${PROJECT_SOURCE_DIR}/tests/python/run_tests.sh ${CMAKE_BINARY_DIR})
    set_tests_properties(Python.Bindings PROPERTIES TIMEOUT 900)
  endif()
endif()
