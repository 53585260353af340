# libFuzzer harnesses for fsw's readers, the transfer-function JSON parser, the CLI's option
# parsing (issue 19) and the viewer's client messages. A project of its own, not part of the
# top-level build:
#
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14
#   cmake --build build-fuzz -j2
#   build-fuzz/fuzz_nrrd -max_total_time=60 build-fuzz/corpus/nrrd
#
# (scripts/fuzz.sh does all of it.) The library is the top-level project's (its dependencies and
# embedded kernels), added here with every source compiled for fuzzing:
# -fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow; only the targets the harnesses
# link are built (the OpenCL and clFFT parts are compiled but not exercised).
cmake_minimum_required(VERSION 3.18)
project(fsw_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
endif()

set(FSW_FUZZ_SANITIZERS "address,undefined,float-cast-overflow")
set(CMAKE_BUILD_TYPE Fuzz CACHE STRING "Build type" FORCE)
set(CMAKE_C_FLAGS_FUZZ "-O1 -g")
set(CMAKE_CXX_FLAGS_FUZZ "-O1 -g")
add_compile_options(-fsanitize=fuzzer-no-link,${FSW_FUZZ_SANITIZERS}
                    -fno-sanitize-recover=all -fno-omit-frame-pointer)

set(FSW_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(FSW_BUILD_BENCH OFF CACHE BOOL "" FORCE)
set(FSW_BUILD_PYTHON OFF CACHE BOOL "" FORCE)
get_filename_component(FSW_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
add_subdirectory(${FSW_ROOT} fsw EXCLUDE_FROM_ALL)

find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)

# One executable per harness: fuzz_<name> from fuzz_<name>.cpp.
set(FSW_FUZZ_HARNESSES raw nrrd nrrd_detached nifti nifti_gz metaimage metaimage_detached den
                       dicom tiff tf_json cli_options viewer_message volume_box)
foreach(name ${FSW_FUZZ_HARNESSES})
  set(sources fuzz_${name}.cpp)
  if(name STREQUAL "cli_options")
    # The tool's option parsing (host/cli) without its main() and without `fsw view` (the
    # viewer's server, which the harness does not add): the harness builds the same CLI::App
    # and stops after the checks that precede the render.
    file(GLOB cli_sources ${FSW_ROOT}/host/cli/*.cpp)
    list(FILTER cli_sources EXCLUDE REGEX "/(main|view_command)\\.cpp$")
    list(APPEND sources ${cli_sources})
  elseif(name STREQUAL "viewer_message")
    # The viewer's message parser (viewer/state.cpp) by itself: the fsw_viewer library links
    # the shared libfsw, Boost.Beast and the image encoders, none of which the parser uses.
    list(APPEND sources ${FSW_ROOT}/viewer/state.cpp)
  endif()
  add_executable(fuzz_${name} ${sources})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${FSW_ROOT}/host
                                                  ${FSW_ROOT}/host/cli ${FSW_ROOT}/viewer)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${FSW_FUZZ_SANITIZERS})
  target_link_libraries(fuzz_${name} PRIVATE fsw_internal ZLIB::ZLIB)
  if(name STREQUAL "cli_options")
    target_link_libraries(fuzz_${name} PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
  elseif(name STREQUAL "viewer_message")
    target_link_libraries(fuzz_${name} PRIVATE nlohmann_json::nlohmann_json)
  endif()
endforeach()
