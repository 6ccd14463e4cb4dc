# The Python package, laid out in the build tree as it is imported:
#   BUILD/python/inkmat/__init__.py        the Python side (python/inkmat/__init__.py)
#   BUILD/python/inkmat/_inkmat.*.so       the extension (python/inkmat_module.cpp)
#   BUILD/python/inkmat/<helpers>          the image codec and the model reader, found beside
#                                          the extension (core/install_paths.h)
# so that PYTHONPATH=BUILD/python makes `import inkmat` work.
set(INKMAT_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR}/python/inkmat)
pybind11_add_module(inkmat_python MODULE NO_EXTRAS python/inkmat_module.cpp)  # NO_EXTRAS: no LTO (a serial link step)
set_target_properties(inkmat_python PROPERTIES OUTPUT_NAME _inkmat LIBRARY_OUTPUT_DIRECTORY ${INKMAT_PYTHON_DIR})
target_link_libraries(inkmat_python PRIVATE inkmat::inkmat)
inkmat_defaults(inkmat_python)
add_custom_command(TARGET inkmat_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_SOURCE_DIR}/python/inkmat/__init__.py ${INKMAT_PYTHON_DIR}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:inkmat_image_codec> ${INKMAT_PYTHON_DIR}/
  COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:inkmat_mesh_reader> ${INKMAT_PYTHON_DIR}/
  COMMENT "the Python package in ${INKMAT_PYTHON_DIR}")
add_dependencies(inkmat_python inkmat_image_codec inkmat_mesh_reader)

# Installed as Debian installs Python packages (PREFIX/lib/python3/dist-packages/inkmat), with
# the helpers beside the extension, where it looks first (core/install_paths.h).
set(INKMAT_PYTHON_INSTALL_DIR lib/python3/dist-packages/inkmat CACHE STRING "where cmake --install puts the Python package, under the prefix")
install(TARGETS inkmat_python LIBRARY DESTINATION ${INKMAT_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES python/inkmat/__init__.py DESTINATION ${INKMAT_PYTHON_INSTALL_DIR} COMPONENT python)
install(TARGETS inkmat_mesh_reader RUNTIME DESTINATION ${INKMAT_PYTHON_INSTALL_DIR} COMPONENT python)
install(TARGETS inkmat_image_codec LIBRARY DESTINATION ${INKMAT_PYTHON_INSTALL_DIR} COMPONENT python)
