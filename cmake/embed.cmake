# facemote_embed_text(OUT_HEADER VAR_NAME INPUT): a header with `inline constexpr char VAR_NAME[]`
# holding INPUT's text, regenerated when INPUT changes. Used for the default tables.
function(facemote_embed_text out_header var_name input)
  add_custom_command(
    OUTPUT "${out_header}"
    COMMAND ${CMAKE_COMMAND} -DIN=${input} -DOUT=${out_header} -DVAR=${var_name}
            -P "${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake"
    DEPENDS "${input}" "${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake"
    VERBATIM)
endfunction()
