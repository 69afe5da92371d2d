# Warnings for every cdpr target; errors in CI (CDPR_WARNINGS_AS_ERRORS=ON).
function(cdpr_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion $<$<BOOL:${CDPR_WARNINGS_AS_ERRORS}>:-Werror>
    # GCC 12's -Wrestrict misfires on std::string concatenation in libstdc++ (GCC PR 105329).
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endfunction()

if(CDPR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
