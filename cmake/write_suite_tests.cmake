# Writes one ctest test per GoogleTest suite of TEST_EXECUTABLE into OUTPUT (run after each build
# of the test program; cmake/InkmatTestSuites.cmake). A suite runs in one process: the test
# program loads ~260 shared libraries (OpenImageIO's), about half a second a process, which
# one process per test paid ~600 times per configuration.
#   -D TEST_EXECUTABLE=... -D OUTPUT=... -D TIMEOUT=...
execute_process(COMMAND "${TEST_EXECUTABLE}" --gtest_list_tests
                OUTPUT_VARIABLE listing RESULT_VARIABLE status TIMEOUT 120)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} --gtest_list_tests failed (${status}):\n${listing}")
endif()
string(REPLACE "\n" ";" lines "${listing}")
set(script "# Written by cmake/write_suite_tests.cmake from ${TEST_EXECUTABLE} --gtest_list_tests.\n")
set(suites 0)
foreach(line IN LISTS lines)
  # Suite lines start in column 0 and end with '.' (a parameterised suite: "Prefix/Suite.").
  if(line MATCHES "^([A-Za-z0-9_/]+)\\.$")
    set(suite "${CMAKE_MATCH_1}")
    string(APPEND script "add_test([=[${suite}]=] \"${TEST_EXECUTABLE}\" [=[--gtest_filter=${suite}.*]=])\n")
    string(APPEND script "set_tests_properties([=[${suite}]=] PROPERTIES TIMEOUT ${TIMEOUT})\n")
    math(EXPR suites "${suites} + 1")
  endif()
endforeach()
if(suites EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} lists no test suites:\n${listing}")
endif()
file(WRITE "${OUTPUT}.tmp" "${script}")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
