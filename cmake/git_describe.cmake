# Run at every build (the gransph_git_describe target): writes OUT, a source file naming the
# commit the tree is at (`git describe --always --dirty`), so a binary, its log and its
# checkpoints name the commit it was built from, not the one the build was configured at. The
# file is rewritten only when the name changes, so an unchanged tree recompiles nothing.
execute_process(COMMAND git describe --always --dirty
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT describe)
  set(describe "unknown")
endif()
set(text "// Written at build time by cmake/git_describe.cmake: do not edit.\n#include \"gransph/core/version.hpp\"\n\nconst char* gransph::git_describe() { return \"${describe}\"; }\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
