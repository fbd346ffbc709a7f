# Strict warnings for our own code; emitted code is compiled with the same set plus -Werror in tests.
set(MAGGI_WARNINGS -Wall -Wextra -Wpedantic)
set(MAGGI_STRICT_FLAGS -Wall -Wextra -Wpedantic -Werror)
function(maggi_warnings target)
  target_compile_options(${target} PRIVATE ${MAGGI_WARNINGS})
endfunction()

option(MAGGI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(MAGGI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
