# Warning and sanitizer flags for i2a's own targets (never for generated vendor code).
function(i2a_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(I2A_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(I2A_SANITIZE)
  add_compile_options(-fsanitize=${I2A_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${I2A_SANITIZE})
endif()
