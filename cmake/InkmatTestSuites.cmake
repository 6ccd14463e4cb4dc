# inkmat_add_test_suites(TARGET TIMEOUT seconds): one ctest test per GoogleTest suite of TARGET,
# listed after each build of it (cmake/write_suite_tests.cmake), like gtest_discover_tests but a
# process per suite instead of per test. `ctest -R Suite` picks a suite; a failing test is
# named in the output of --output-on-failure.
set(INKMAT_SUITE_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/write_suite_tests.cmake")

function(inkmat_add_test_suites target)
  cmake_parse_arguments(ARG "" "TIMEOUT" "" ${ARGN})
  set(output "${CMAKE_CURRENT_BINARY_DIR}/${target}_suites.cmake")
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -D "TEST_EXECUTABLE=$<TARGET_FILE:${target}>" -D "OUTPUT=${output}"
            -D "TIMEOUT=${ARG_TIMEOUT}" -P "${INKMAT_SUITE_SCRIPT}"
    VERBATIM)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${output}")
endfunction()
