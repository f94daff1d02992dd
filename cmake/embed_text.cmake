# Script mode: writes OUT, a header defining VAR as the text of IN.
file(READ "${IN}" text)
file(WRITE "${OUT}" "#pragma once\n// Generated from ${IN}; do not edit.\ninline constexpr char ${VAR}[] = R\"facemote_embed(${text})facemote_embed\";\n")
