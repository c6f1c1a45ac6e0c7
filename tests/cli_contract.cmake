# The command-line contract: N lines in, N lines out, exit status 0/1/2.
function(run expected_rc)
  execute_process(COMMAND ${CONCUR} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "concur ${ARGN}: exit ${rc}, expected ${expected_rc}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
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
run(2)

# Found by fuzzing: mu = 1e300 (sectors of nearly 180 degrees) with extreme
# magnitudes used to crash the Boolean polygon; it must be judged.
run(0 judge --as-double ${DATA}/regression_huge_mu.jsonl)
if(NOT out MATCHES "\"exists\":(true|false)")
  message(FATAL_ERROR "regression_huge_mu not judged:\n${out}")
endif()
