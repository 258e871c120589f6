# Instrumented builds, each in its own folder (scripts/test runs the first, scripts/fuzz the second):
#   SKY_SANITIZE  AddressSanitizer + UndefinedBehaviorSanitizer on everything built (the core and the tests);
#                 any undefined behaviour aborts the test (no recovery), so a clean run means clean.
#   SKY_FUZZ      clang's libFuzzer targets in tests/fuzz (readers, intake, the whole pipeline), the core
#                 instrumented for coverage as well as ASan + UBSan. Needs clang (clang-14 on Debian 12).
# Debian's OpenMesh shared library is not instrumented: ASan still sees every allocation through its malloc,
# it only cannot check accesses made inside OpenMesh's own code.
option(SKY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SKY_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; implies the sanitizers)" OFF)

if(SKY_SANITIZE OR SKY_FUZZ)
  # Line tables are all a sanitizer report needs (file:line in its stack); full debug info of the Eigen-heavy
  # core made the instrumented build the slowest part of scripts/test.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SKY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SKY_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14 "
      "-DCMAKE_C_COMPILER=clang-14, or use scripts/fuzz")
  endif()
  # Coverage feedback everywhere; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
