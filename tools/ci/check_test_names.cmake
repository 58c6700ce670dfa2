# Fails if any Catch2 TEST_CASE or SCENARIO name under TESTS_DIR contains ';': catch_discover_tests
# splits such a name into entries that match no test case (issue 10 item 25).
#   cmake -DTESTS_DIR=<source>/tests -P tools/ci/check_test_names.cmake
if(NOT TESTS_DIR)
  message(FATAL_ERROR "check_test_names: pass -DTESTS_DIR=<source>/tests")
endif()
file(GLOB_RECURSE sources "${TESTS_DIR}/*.cpp" "${TESTS_DIR}/*.hpp")
set(offenders 0)
foreach(source IN LISTS sources)
  file(READ "${source}" content)
  # The name is the first string literal after the macro's '('; a ';' before its closing quote
  # is inside the name. (';' is CMake's list separator, so the match is escaped before printing.)
  string(REGEX MATCHALL "(TEST_CASE\\(|SCENARIO\\(|TEST_CASE_METHOD\\([^,)]*,)[ \t\r\n]*\"[^\"]*;[^\"]*\""
         matches "${content}")
  if(matches)
    string(REPLACE ";" "\\;" printable "${matches}")
    message(SEND_ERROR "${source}: a test case name contains ';': ${printable}")
    math(EXPR offenders "${offenders} + 1")
  endif()
endforeach()
list(LENGTH sources scanned)
if(offenders GREATER 0)
  message(FATAL_ERROR "check_test_names: ${offenders} file(s) with ';' in a test case name")
endif()
message(STATUS "check_test_names: ${scanned} files, no test case name contains ';'")
