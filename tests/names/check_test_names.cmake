# Fails if a Catch2 test name of EXE holds a character CTest's test discovery cannot carry
# ('[', ']' or ';' split or merge CMake list items). One such name once merged 19 planning test
# cases into one CTest entry that matched nothing and "passed" without running them.
execute_process(COMMAND "${EXE}" --list-test-names-only OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc MATCHES "^[0-9]+$")
  message(FATAL_ERROR "${EXE} --list-test-names-only failed: ${rc}")
endif()
# Shown as ‹[› ‹]› ‹,›: CMake strings cannot print unbalanced brackets inside lists.
string(REPLACE "[" "‹[›" out "${out}")
string(REPLACE "]" "‹]›" out "${out}")
string(REPLACE ";" "‹,›" out "${out}")
string(REGEX MATCHALL "[^\n]*‹[^\n]*" bad "${out}")
if(bad)
  string(REPLACE ";" "\n  " bad "${bad}")
  message(FATAL_ERROR "test names CTest cannot register (no '[', ']' or ';' allowed):\n  ${bad}")
endif()
message(STATUS "${EXE}: test names are fine")
