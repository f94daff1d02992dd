# A project that uses facemote as an installed package (tests/package/consumer_test.cmake writes
# main.cpp beside this file from README.md's Library example).
cmake_minimum_required(VERSION 3.25)
project(facemote_consumer LANGUAGES CXX)
find_package(facemote 0.1 REQUIRED)
add_executable(library_example main.cpp)
target_link_libraries(library_example PRIVATE facemote::vulkan)
