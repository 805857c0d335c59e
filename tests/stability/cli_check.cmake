# Runs the pressdem command line and checks its exit status and messages (stability tests through
# the CLI). Variables: EXE (the pressdem executable), ARGS (its arguments, separated by '|'),
# EXPECT_RC (exit status), EXPECT (texts the combined stdout + stderr must contain, separated by '|'),
# OUT (a results folder, emptied first; optional).
string(REPLACE "|" ";" args "${ARGS}")
string(REPLACE "|" ";" expect "${EXPECT}")
if(OUT)
  file(REMOVE_RECURSE "${OUT}")
endif()
execute_process(COMMAND "${EXE}" ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
set(all "${out}${err}")
message(STATUS "pressdem ${args}: exit ${rc}\n${all}")
if(NOT "${rc}" STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "exit status ${rc}, expected ${EXPECT_RC}")
endif()
foreach(text IN LISTS expect)
  string(FIND "${all}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the output does not contain '${text}'")
  endif()
endforeach()
