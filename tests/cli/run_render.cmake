# Runs one `icvk render` end to end and checks what it did (cmake -P; see render_cli_tests.cmake).
#
#   EXE           the icvk binary
#   ARGS          its arguments (a ;-list)
#   WORKDIR       emptied and created first; the command runs there unless CWD is given
#   CWD           run in this directory instead (outputs should then name WORKDIR explicitly)
#   MKDIRS        directories to create in WORKDIR before the run
#   RC            the exit code expected: a number, or "error" for any ordinary failure (1 to 125:
#                 not 0, and not a crash, a signal or a shell-level failure)
#   REGEX         must match stdout and stderr together (newlines read as spaces)
#   STDOUT_REGEX  must match stdout alone; STDERR_REGEX likewise for stderr
#   NOT_REGEX     must not match stdout and stderr together
#   FILES         files (relative to WORKDIR) that must exist afterwards and be non-empty; .exr,
#                 .png and .json ones are also checked for their magic bytes / being valid JSON.
#                 No other file may be left in WORKDIR (no stray output, no temporary file).
#   JSON          a JSON file (relative to WORKDIR) to check further with JSON_CHECKS:
#                 "a.b=VALUE" (string(JSON GET) of a.b equals VALUE; booleans read ON / OFF) or
#                 "a.b:TYPE" (its type is TYPE: NUMBER, STRING, ARRAY, OBJECT, BOOLEAN)
#   TIMEOUT       seconds before the command is killed (default 120)
# Every option but EXE, WORKDIR and RC may be given empty, which means "no such check".
cmake_minimum_required(VERSION 3.20)

foreach(var EXE WORKDIR RC)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_render.cmake: ${var} not given")
  endif()
endforeach()
if("${TIMEOUT}" STREQUAL "")
  set(TIMEOUT 120)
endif()

file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
foreach(dir IN LISTS MKDIRS)
  file(MAKE_DIRECTORY "${WORKDIR}/${dir}")
endforeach()
if("${CWD}" STREQUAL "")
  set(CWD "${WORKDIR}")
endif()

execute_process(COMMAND ${EXE} ${ARGS} WORKING_DIRECTORY "${CWD}" TIMEOUT ${TIMEOUT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REPLACE ";" " " shown_args "${ARGS}")
set(report "command: ${EXE} ${shown_args}\n(in ${CWD})\nexit: ${rc}\n--- stdout:\n${out}--- stderr:\n${err}---")

set(problems "")
function(problem text)
  set(problems "${problems}  - ${text}\n" PARENT_SCOPE)
endfunction()

# The exit code. A crash or a timeout gives a text (e.g. "Segmentation fault", "Process terminated
# due to timeout") rather than a number: never what a test expects.
if(NOT rc MATCHES "^[0-9]+$")
  problem("did not exit normally: ${rc}")
elseif(RC STREQUAL "error")
  if(rc EQUAL 0 OR rc GREATER 125)
    problem("expected an ordinary failure (exit code 1 to 125), got ${rc}")
  endif()
elseif(NOT rc EQUAL RC)
  problem("expected exit code ${RC}, got ${rc}")
endif()

string(REPLACE "\n" " " all "${out} ${err}")
if(NOT "${REGEX}" STREQUAL "" AND NOT all MATCHES "${REGEX}")
  problem("output does not match '${REGEX}'")
endif()
if(NOT "${STDOUT_REGEX}" STREQUAL "")
  string(REPLACE "\n" " " flat "${out}")
  if(NOT flat MATCHES "${STDOUT_REGEX}")
    problem("stdout does not match '${STDOUT_REGEX}'")
  endif()
endif()
if(NOT "${STDERR_REGEX}" STREQUAL "")
  string(REPLACE "\n" " " flat "${err}")
  if(NOT flat MATCHES "${STDERR_REGEX}")
    problem("stderr does not match '${STDERR_REGEX}'")
  endif()
endif()
if(NOT "${NOT_REGEX}" STREQUAL "" AND all MATCHES "${NOT_REGEX}")
  problem("output matches '${NOT_REGEX}', which it must not")
endif()

# Files: exactly those expected, each non-empty and of the right kind.
foreach(f IN LISTS FILES)
  set(path "${WORKDIR}/${f}")
  if(NOT EXISTS "${path}" OR IS_DIRECTORY "${path}")
    problem("${f} was not written")
    continue()
  endif()
  file(SIZE "${path}" size)
  if(size EQUAL 0)
    problem("${f} is empty")
    continue()
  endif()
  file(READ "${path}" magic LIMIT 4 HEX)
  if(f MATCHES "\\.exr$" AND NOT magic STREQUAL "762f3101")
    problem("${f} is not an OpenEXR file (starts with ${magic})")
  elseif(f MATCHES "\\.png$" AND NOT magic STREQUAL "89504e47")
    problem("${f} is not a PNG file (starts with ${magic})")
  elseif(f MATCHES "\\.json$")
    file(READ "${path}" text)
    string(JSON type ERROR_VARIABLE json_error TYPE "${text}")
    if(json_error)
      problem("${f} is not valid JSON: ${json_error}")
    endif()
  endif()
endforeach()
file(GLOB_RECURSE left RELATIVE "${WORKDIR}" LIST_DIRECTORIES false "${WORKDIR}/*")
foreach(f IN LISTS left)
  if(NOT f IN_LIST FILES)
    problem("unexpected file left behind: ${f}")
  endif()
endforeach()

if(NOT "${JSON}" STREQUAL "")
  file(READ "${WORKDIR}/${JSON}" text)
  foreach(check IN LISTS JSON_CHECKS)
    if(check MATCHES "^([^=:]+)=(.*)$")
      set(mode GET)
    elseif(check MATCHES "^([^=:]+):(.*)$")
      set(mode TYPE)
    else()
      message(FATAL_ERROR "run_render.cmake: bad JSON check '${check}'")
    endif()
    set(want "${CMAKE_MATCH_2}")
    string(REPLACE "." ";" members "${CMAKE_MATCH_1}")
    string(JSON got ERROR_VARIABLE json_error ${mode} "${text}" ${members})
    if(json_error)
      problem("${JSON}: ${CMAKE_MATCH_1}: ${json_error}")
    elseif(NOT got STREQUAL want)
      problem("${JSON}: ${CMAKE_MATCH_1} is '${got}', expected '${want}'")
    endif()
  endforeach()
endif()

if(problems)
  message(FATAL_ERROR "${report}\nproblems:\n${problems}")
endif()
message(STATUS "${report}\nok")
