# Strict warnings for our own code; emitted code is compiled with the same set plus -Werror in tests.
set(MAGGI_WARNINGS -Wall -Wextra -Wpedantic)
# CI builds the project's own targets with warnings as errors (.ci/run); dependencies' headers are
# included as system headers and do not count.
option(MAGGI_WERROR "Treat warnings in the project's own code as errors" OFF)
if(MAGGI_WERROR)
  list(APPEND MAGGI_WARNINGS -Werror)
  # GCC 12 reports -Wrestrict inside libstdc++'s own string concatenation at -O3 (GCC bug 105329, a
  # false positive in char_traits.h, not in our code): it stays a warning, not an error.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
     AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    list(APPEND MAGGI_WARNINGS -Wno-error=restrict)
  endif()
endif()
set(MAGGI_STRICT_FLAGS -Wall -Wextra -Wpedantic -Werror)
function(maggi_warnings target)
  target_compile_options(${target} PRIVATE ${MAGGI_WARNINGS})
endfunction()

option(MAGGI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(MAGGI_SANITIZE)
  # float-cast-overflow is not part of -fsanitize=undefined: a double too large for its integer
  # (rk4's step count at step 1e-300) must stop the run, not pass silently
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=undefined,float-cast-overflow
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

# MAGGI_FUZZ: every object instrumented for libFuzzer's coverage, with ASan and UBSan
if(MAGGI_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
