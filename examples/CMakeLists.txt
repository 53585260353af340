# The examples, built against an installed fsw (find_package(fsw) -> fsw::fsw):
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/where/fsw/is/installed
# The install-consumer test (tests/consumer) builds and runs them so in CI.
cmake_minimum_required(VERSION 3.18)
project(fsw_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(fsw 2.1 REQUIRED)
foreach(example render_from_memory turntable)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE fsw::fsw)
endforeach()
