# Script mode (tests/package/CMakeLists.txt passes the variables): installs facemote, builds the
# README's Library example against the installed package and runs it.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT status EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "failed (${status}): ${command}\n${out}")
  endif()
endfunction()

file(REMOVE_RECURSE "${PREFIX}" "${WORK}")
run("${CMAKE_COMMAND}" --install "${FACEMOTE_BUILD}" --prefix "${PREFIX}")

# The example is README.md's first C++ block after "## Library": its #includes at the top, its
# statements as the body of main().
file(READ "${README}" readme)
string(FIND "${readme}" "## Library" at)
if(at EQUAL -1)
  message(FATAL_ERROR "README.md has no \"## Library\" section")
endif()
string(SUBSTRING "${readme}" ${at} -1 readme)
string(REGEX MATCH "```cpp\n(.*)" block "${readme}")
string(FIND "${CMAKE_MATCH_1}" "```" end)
string(SUBSTRING "${CMAKE_MATCH_1}" 0 ${end} example)
string(REGEX MATCHALL "#include[^\n]*\n" includes "${example}")
string(REGEX REPLACE "#include[^\n]*\n" "" body "${example}")
string(JOIN "" includes ${includes})
file(MAKE_DIRECTORY "${WORK}/src")
file(COPY "${CONSUMER}/CMakeLists.txt" DESTINATION "${WORK}/src")
file(WRITE "${WORK}/src/main.cpp"
     "// Generated from README.md's Library example by tests/package/consumer_test.cmake.\n"
     "${includes}\nint main() {\n${body}}\n")

run("${CMAKE_COMMAND}" -S "${WORK}/src" -B "${WORK}/build" -G "${GENERATOR}"
    "-DCMAKE_PREFIX_PATH=${PREFIX}" "-DCMAKE_CXX_COMPILER=${CXX}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
    "-DCMAKE_CXX_FLAGS=${FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${FLAGS}")
run("${CMAKE_COMMAND}" --build "${WORK}/build")

# Run where the example expects its clips, writing out-0.fap and out-1.fap.
file(MAKE_DIRECTORY "${WORK}/run")
file(COPY "${DATA}/beg.fap" "${DATA}/joy.fap" DESTINATION "${WORK}/run")
execute_process(COMMAND "${WORK}/build/library_example" WORKING_DIRECTORY "${WORK}/run"
                RESULT_VARIABLE status ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the Library example exited ${status}: ${err}")
endif()
foreach(job 0 1)
  if(NOT EXISTS "${WORK}/run/out-${job}.fap")
    message(FATAL_ERROR "the Library example wrote no out-${job}.fap")
  endif()
endforeach()

# The installed command, on the same jobs, writes the same bytes (with --masks keep: the example
# writes the backend's masks as they come, the command widens them by default).
if(CLI)
  set(facemote "${PREFIX}/bin/facemote")
  run("${facemote}" apply "${WORK}/run/beg.fap" -o "${WORK}/run/cli-0.fap" --space -1 --time -1
      --backend vulkan --masks keep)
  run("${facemote}" apply "${WORK}/run/joy.fap" -o "${WORK}/run/cli-1.fap" --space 0.5 --weight 1
      --backend vulkan --masks keep)
  foreach(job 0 1)
    execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${WORK}/run/out-${job}.fap"
                            "${WORK}/run/cli-${job}.fap" RESULT_VARIABLE differ)
    if(NOT differ EQUAL 0)
      message(FATAL_ERROR "out-${job}.fap differs from facemote apply's output for job ${job}")
    endif()
  endforeach()
endif()
message(STATUS "the Library example built against the installed package and ran")
