# The README's Library example, built as another project builds it: against facemote installed
# from this build tree, found with find_package(facemote), then run on two shared clips; with the
# command built, its outputs must be the bytes `facemote apply` writes for the same jobs.
set(consumer_flags "")
if(FACEMOTE_SANITIZE OR FACEMOTE_FUZZ)
  # The installed libraries are instrumented; the consumer must link the sanitizer runtimes.
  set(consumer_flags "-fsanitize=address,undefined")
endif()
add_test(NAME package.consumer
         COMMAND "${CMAKE_COMMAND}"
                 "-DFACEMOTE_BUILD=${PROJECT_BINARY_DIR}"
                 "-DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install"
                 "-DREADME=${PROJECT_SOURCE_DIR}/README.md"
                 "-DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer"
                 "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/work"
                 "-DDATA=${FACEMOTE_SHARED_DATA}/xface"
                 "-DGENERATOR=${CMAKE_GENERATOR}"
                 "-DCXX=${CMAKE_CXX_COMPILER}"
                 "-DBUILD_TYPE=${CMAKE_BUILD_TYPE}"
                 "-DFLAGS=${consumer_flags}"
                 "-DCLI=$<BOOL:${FACEMOTE_BUILD_CLI}>"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake")
set_tests_properties(package.consumer PROPERTIES LABELS package TIMEOUT 600)
