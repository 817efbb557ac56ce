# Included by the top-level CMakeLists.txt when TESTBED_FUZZ=ON, before any library is defined:
# checks for clang and instruments every target that follows for libFuzzer (coverage feedback)
# and with AddressSanitizer + UndefinedBehaviorSanitizer. The fuzz targets themselves (fuzz/) add
# -fsanitize=fuzzer at link time, which brings libFuzzer's main().
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR
    "TESTBED_FUZZ=ON needs clang (libFuzzer is -fsanitize=fuzzer, which g++ does not have); the C++ "
    "compiler is ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}. Configure a separate build "
    "directory with: CC=clang CXX=clang++ cmake -S . -B build-fuzz -DTESTBED_FUZZ=ON "
    "-DCMAKE_BUILD_TYPE=RelWithDebInfo (apt-get install clang libclang-rt-dev, as tools/install-deps "
    "does).")
endif()
# -fno-sanitize-recover: undefined behaviour aborts, so libFuzzer records it as a crash.
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                    -fno-sanitize-recover=all)
add_link_options(-fsanitize=address,undefined)
message(STATUS "testbed: fuzzing build (libFuzzer, address, undefined) with "
               "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
