# I2A_FUZZ: every i2a target is compiled with libFuzzer's coverage instrumentation and with
# AddressSanitizer and UndefinedBehaviorSanitizer (an undefined-behaviour report aborts, so the
# fuzzer counts it as a crash); the fuzzers in fuzz/ add libFuzzer's main. Needs clang.
if(I2A_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "I2A_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                        "-DCMAKE_C_COMPILER=clang, or use `scripts/dev fuzz`")
  endif()
  if(I2A_SANITIZE)
    message(FATAL_ERROR "I2A_FUZZ already enables address,undefined: leave I2A_SANITIZE empty")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
