# CTest script (fuzz/CMakeLists.txt, test fuzz_carmen_long_line): memory in proportion to the
# input. Writes one CARMEN line of 4 million fields (8 MB) and runs the CARMEN fuzz target on it
# with a 32 MB limit on any single allocation. The reader once held such a line and a 16-byte view
# of each of its fields (a 64 MB vector here; 685 MB of peak memory for a 50 MB line); it now skips
# a line longer than CarmenReadOptions::max_line_bytes (1 MiB) without holding it.
# Usage: cmake -DFUZZER=bin/carmen_fuzzer -DOUT=file -P long_line_test.cmake
string(REPEAT "0 " 1000000 million)
string(REPEAT "${million}" 4 fields)
file(WRITE "${OUT}" "FLASER 100000 ${fields}\n")
execute_process(COMMAND "${FUZZER}" -malloc_limit_mb=32 -rss_limit_mb=1024 "${OUT}"
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
file(REMOVE "${OUT}")
if(NOT result EQUAL 0)
  message(FATAL_ERROR "carmen_fuzzer on an 8 MB line failed (${result}):\n${output}")
endif()
