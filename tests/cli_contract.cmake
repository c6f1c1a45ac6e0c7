# The command-line contract: N lines in, N lines out, exit status 0/1/2.
function(run expected_rc)
  execute_process(COMMAND ${CONCUR} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "concur ${ARGN}: exit ${rc}, expected ${expected_rc}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

run(1 judge ${DATA}/mixed.jsonl)
string(REGEX MATCHALL "\n" newlines "${out}")
list(LENGTH newlines n)
if(NOT n EQUAL 4)
  message(FATAL_ERROR "expected 4 output lines, got ${n}:\n${out}")
endif()
foreach(pattern "^{\"id\":1,\"exists\":true,\"sectors\"" "\n{\"id\":null,\"error\":\"invalid JSON" "\n{\"id\":3,\"exists\":false,\"sectors\".*\"tangent\":true"
                "\n{\"id\":4,\"error\":\"contacts: positions")
  if(NOT out MATCHES "${pattern}")
    message(FATAL_ERROR "output does not match ${pattern}:\n${out}")
  endif()
endforeach()
run(0 judge ${DATA}/good.jsonl)
run(2 judge --no-such-flag)
run(2 judge ${DATA}/does-not-exist.jsonl)
# A directory opens on Linux and fails only when read: refused up front, by name.
run(2 judge ${DATA})
if(NOT err MATCHES "cannot open [^\n]*data \\(a directory\\)")
  message(FATAL_ERROR "a directory as input not named:\n${err}")
endif()
run(2 validate ${DATA} ${DATA}/good.jsonl)
run(2)

# Found by fuzzing: mu = 1e300 (sectors of nearly 180 degrees) with extreme
# magnitudes used to crash the Boolean polygon; it must be judged.
run(0 judge --as-double ${DATA}/regression_huge_mu.jsonl)
if(NOT out MATCHES "\"exists\":(true|false)")
  message(FATAL_ERROR "regression_huge_mu not judged:\n${out}")
endif()

# A repeated id is an error line naming the first line with it; the check can be turned off.
file(READ ${DATA}/good.jsonl good)
string(REGEX REPLACE "\n.*" "" first "${good}")
file(WRITE ${OUT}/repeated.jsonl "${first}\n${first}\n")
run(1 judge ${OUT}/repeated.jsonl)
if(NOT out MATCHES "\n{\"id\":[^\n]*\"error\":\"id: [^\n]* repeats the id of line 1 ")
  message(FATAL_ERROR "repeated id not reported:\n${out}")
endif()
run(0 judge --allow-duplicate-ids ${OUT}/repeated.jsonl)
