# ius-report (issue 13 item 3): the HTML report of an `ius run` folder, a python3 script on
# Debian's python3-matplotlib and python3-numpy. Installed with the tools.
install(PROGRAMS ius-report DESTINATION bin COMPONENT tools)

# Debian's interpreter, not the first python3 on PATH (a pyenv or venv one lacks Debian's
# modules); the script's shebang names it too.
find_program(IUS_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT IUS_SYSTEM_PYTHON3)
  message(STATUS "ius-report: no /usr/bin/python3, its test is not registered")
  return()
endif()
# The report on synthetic run folders (tests/report): a few seconds, python only, so it runs
# in the Release pass and not under the sanitizers (label no_sanitizer).
add_test(NAME ius_report
         COMMAND ${IUS_SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/report/test_report.py
                 --report ${CMAKE_CURRENT_SOURCE_DIR}/ius-report
                 --work-dir ${CMAKE_CURRENT_BINARY_DIR}/report_test)
set_tests_properties(ius_report PROPERTIES LABELS "report;no_sanitizer")
