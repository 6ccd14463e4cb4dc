# What `cmake --install` (and `make install PREFIX=...`, `make package`) installs:
#   include/inkmat/inkmat.h                the public API (the internal headers are not installed)
#   lib/libinkmat.a (or .so.VERSION)       with, when static, the stages it links (libinkmat_*.a)
#   lib/cmake/inkmat/                      inkmatConfig.cmake, inkmatConfigVersion.cmake: inkmat::inkmat
#   lib/pkgconfig/inkmat.pc                for pkg-config (`--static` for a static libinkmat)
#   bin/inkmat                             the CLI
#   libexec/inkmat/                        the helpers: the image codec module and the model reader
#   share/doc/inkmat/                      README, LICENSE, the scene format
include(CMakePackageConfigHelpers)
set(INKMAT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/inkmat)

install(FILES include/inkmat/inkmat.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/inkmat COMPONENT dev)
set(inkmat_installed inkmat)
if(NOT INKMAT_SHARED)  # a static libinkmat needs the stage archives it links
  list(APPEND inkmat_installed inkmat_pipeline inkmat_output inkmat_ink inkmat_abstraction inkmat_render inkmat_scene inkmat_core)
endif()
install(TARGETS ${inkmat_installed} EXPORT inkmatTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT lib NAMELINK_COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS inkmat_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT bin)
install(TARGETS inkmat_mesh_reader RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/inkmat COMPONENT lib)
install(TARGETS inkmat_image_codec LIBRARY DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/inkmat COMPONENT lib)
install(FILES README.md LICENSE docs/SCENE.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT bin)

install(EXPORT inkmatTargets NAMESPACE inkmat:: DESTINATION ${INKMAT_CMAKE_DIR} COMPONENT dev)
install(FILES cmake/InkmatFindLibraries.cmake DESTINATION ${INKMAT_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(cmake/inkmatConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/inkmatConfig.cmake
                              INSTALL_DESTINATION ${INKMAT_CMAKE_DIR})
# 0.x: a minor release may change the API, so only the same MAJOR.MINOR is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/inkmatConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/inkmatConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/inkmatConfigVersion.cmake
        DESTINATION ${INKMAT_CMAKE_DIR} COMPONENT dev)

# pkg-config: the prefix found from the file's own place, so that the tree can move.
file(RELATIVE_PATH INKMAT_PC_TO_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
if(INKMAT_SHARED)
  set(INKMAT_PC_LIBS_PRIVATE "")
  set(INKMAT_PC_REQUIRES_PRIVATE "")
else()
  set(INKMAT_PC_LIBS_PRIVATE "-linkmat_pipeline -linkmat_output -linkmat_ink -linkmat_abstraction -linkmat_render -linkmat_scene -linkmat_core -lembree3 -lassimp -ltbb -lopencv_imgproc -lopencv_core -lfftw3 -lxxhash -ldl -pthread")
  set(INKMAT_PC_REQUIRES_PRIVATE "cairo")
endif()
configure_file(cmake/inkmat.pc.in ${CMAKE_CURRENT_BINARY_DIR}/inkmat.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/inkmat.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)

# `make package`: a Debian package of the whole installation, its dependencies found by
# dpkg-shlibdeps from the programs and libraries it holds (plus the -dev packages a static
# libinkmat's users link).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME inkmat)
set(CPACK_PACKAGE_VENDOR "inkmat")
set(CPACK_PACKAGE_CONTACT "inkmat developers <inkmat@invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "pen-and-ink drawings of physically described materials")
set(CPACK_PACKAGE_DESCRIPTION "inkmat draws an object's material (Lafortune BRDF, normal map, diffuse map) under its lights in stipples or hatching, from the material's tone, gloss and texture: a library (C++ API in inkmat/inkmat.h, find_package(inkmat), pkg-config) and the inkmat command.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)  # Debian's; `make package` configures the build for it too
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Besides what dpkg-shlibdeps finds: the chart driver PLplot loads at run time and the font the
# figures use; for a static libinkmat, the development packages its users link.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "plplot-driver-cairo, fonts-dejavu-core, nlohmann-json3-dev")
if(NOT INKMAT_SHARED)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", libembree-dev, libassimp-dev, libtbb-dev, libopencv-imgproc-dev, libfftw3-dev, libxxhash-dev, libcairo2-dev")
endif()
set(CPACK_PACKAGE_FILE_NAME_SUFFIX "")
include(CPack)
