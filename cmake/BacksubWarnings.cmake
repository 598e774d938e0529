# Warnings for the project's own targets, per target (never through add_compile_options or a
# target's INTERFACE, which would reach a consumer's code). Warnings are errors when backsub is
# the top-level project (its own builds and CI); a project that vendors it with add_subdirectory
# sees backsub's warnings but does not fail on them, unless it sets BACKSUB_WARNINGS_AS_ERRORS.
option(BACKSUB_WARNINGS_AS_ERRORS "Fail backsub's own targets on a compiler warning"
       ${PROJECT_IS_TOP_LEVEL})

function(backsub_strict_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra
                         $<$<BOOL:${BACKSUB_WARNINGS_AS_ERRORS}>:-Werror>)
endfunction()
