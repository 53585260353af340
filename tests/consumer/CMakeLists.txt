# A tiny out-of-tree consumer of an installed fsw: find_package(fsw) and link fsw::fsw.
cmake_minimum_required(VERSION 3.18)
project(fsw_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(fsw 2.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE fsw::fsw)
