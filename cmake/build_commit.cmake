# Writes OUT, a header with the facemote version and the git commit the binary is built from
# ("<sha>", "<sha>-dirty" with uncommitted changes to tracked files, "unknown" outside git). Run at
# every build; the header is rewritten only when its text changes, so nothing else recompiles.
execute_process(COMMAND git -C "${SRC}" rev-parse HEAD RESULT_VARIABLE rc
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT rc EQUAL 0 OR commit STREQUAL "")
  set(commit "unknown")
else()
  execute_process(COMMAND git -C "${SRC}" status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE changes ERROR_QUIET)
  if(NOT changes STREQUAL "")
    string(APPEND commit "-dirty")
  endif()
endif()
set(text "#pragma once\ninline constexpr char kFacemoteVersion[] = \"${VERSION}\";\ninline constexpr char kFacemoteCommit[] = \"${commit}\";\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
