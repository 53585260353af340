find_package(GTest REQUIRED)
include(GoogleTest)

# The tests mirror the source folders (tests/volume for host/volume, tests/render/classic for
# host/render/classic, ...) and build into one executable, so that the OpenCL platform and the
# clFFT setup are made once for all of them. Their shared helpers are in tests/support
# (#include "support/..."), the CPU-against-OpenCL comparison they share with fsw-bench in
# testing/ (#include "testing/renderer_traits.hpp").
file(GLOB_RECURSE FSW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# tests/viewer tests the viewer's server, which links the shared library (public API only):
# an executable of its own, below.
list(FILTER FSW_TEST_SOURCES EXCLUDE REGEX "/tests/viewer/")
add_executable(fsw_tests ${FSW_TEST_SOURCES})
target_compile_options(fsw_tests PRIVATE ${FSW_WARNINGS})
target_include_directories(fsw_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/host ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(fsw_tests PRIVATE fsw_research GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_link_libraries(fsw_tests PRIVATE ${TEEM_LIBRARY})  # Teem: the filter tests' oracle
# GDCM: the DICOM tests write their series with gdcm::ImageWriter.
target_include_directories(fsw_tests SYSTEM PRIVATE ${GDCM_INCLUDE_DIR})
target_link_libraries(fsw_tests PRIVATE ${GDCM_LIBRARIES})
target_compile_definitions(fsw_tests PRIVATE
  FSW_PROJECT_VERSION="${PROJECT_VERSION}"
  FSW_LIBRARY_FILE="$<TARGET_FILE:fsw>"
  FSW_PUBLIC_INCLUDE_DIR="${PROJECT_SOURCE_DIR}/include/fsw"
  FSW_KERNELS_DIR="${PROJECT_SOURCE_DIR}/kernels"
  FSW_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  FSW_CLI_PATH="$<TARGET_FILE:fsw-cli>")
if(FSW_SANITIZE)
  target_compile_definitions(fsw_tests PRIVATE FSW_TEST_SANITIZED)
endif()
# The exported-symbols test reads libfsw.so; the CLI tests run the tool.
add_dependencies(fsw_tests fsw fsw-cli)
# CTest labels, one family each (ctest -L opencl): unit, opencl (CPU against OpenCL, on
# PoCL in CI), real-data (volumes of ../shared/data and Debian packages, skipped when absent),
# install (the exported symbols and the installed package's consumers).
gtest_discover_tests(fsw_tests TEST_FILTER "-*RealData*:*OpenCL*:Exports.*"
                     DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS unit)
gtest_discover_tests(fsw_tests TEST_FILTER "*OpenCL*"
                     DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS opencl)
gtest_discover_tests(fsw_tests TEST_FILTER "*RealData*"
                     DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS real-data)
gtest_discover_tests(fsw_tests TEST_FILTER "Exports.*"
                     DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS install)

# Builds a tiny out-of-tree consumer against an install in a temporary prefix and runs it.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
    -DSANITIZE=${FSW_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 LABELS install)

# The viewer's server (viewer/): messages, access rules, encoders, the frame loop and the
# server over loopback. Links the shared library as the tool does (public API only).
file(GLOB FSW_VIEWER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/test_*.cpp)
add_executable(fsw_viewer_tests ${FSW_VIEWER_TEST_SOURCES})
target_compile_options(fsw_viewer_tests PRIVATE ${FSW_WARNINGS})
find_package(PNG REQUIRED)
pkg_check_modules(TURBOJPEG_TESTS REQUIRED IMPORTED_TARGET libturbojpeg)
target_link_libraries(fsw_viewer_tests PRIVATE fsw_viewer GTest::gtest GTest::gtest_main
                                               PNG::PNG PkgConfig::TURBOJPEG_TESTS)
gtest_discover_tests(fsw_viewer_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300
                     LABELS viewer)

# The page in a real headless Chromium (Debian's chromium, driven by puppeteer-core from
# tests/browser/package-lock.json): tests/browser/run.sh starts `fsw view` on a free port.
# On VolPack's brainsmall (libvolpack1-dev, installed by scripts/install-deps.sh) when present,
# the built-in volume otherwise.
set(FSW_BROWSER_VOLUME /usr/share/doc/libvolpack1-dev/examples/brainsmall.den)
if(NOT EXISTS ${FSW_BROWSER_VOLUME})
  set(FSW_BROWSER_VOLUME "")
endif()
add_test(NAME browser_viewer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh $<TARGET_FILE:fsw-cli>
          ${CMAKE_CURRENT_BINARY_DIR}/browser ${FSW_BROWSER_VOLUME})
set_tests_properties(browser_viewer PROPERTIES TIMEOUT 600 LABELS browser RUN_SERIAL ON)

# fsw-mpi against fsw render (tests/mpi/test_fsw_mpi.py): mpirun on loopback and shared memory,
# up to 4 ranks oversubscribed; Debian's Python (numpy, OpenImageIO) compares the images.
if(FSW_BUILD_MPI)
  set(FSW_TEST_PYTHON /usr/bin/python3)
  if(NOT EXISTS ${FSW_TEST_PYTHON})
    set(FSW_TEST_PYTHON python3)
  endif()
  foreach(case classic_gives_the_one_process_image preintegrated_gives_the_one_process_image
               early_ray_termination_stays_within_the_bound
               only_the_layers_covered_rectangles_travel
               a_brick_that_fails_to_read_stops_every_rank_with_one_message
               the_fourier_method_is_not_yet_over_mpi
               slabs_all_nan_take_the_finite_range_of_the_others
               a_report_that_cannot_be_written_is_refused_before_rendering
               the_mpi4py_example_gives_the_one_process_image
               engine_on_four_ranks_gives_the_one_process_image)
    add_test(NAME mpi.${case}
      COMMAND ${FSW_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_fsw_mpi.py
              $<TARGET_FILE:fsw-cli> $<TARGET_FILE:fsw-mpi> FswMpi.test_${case})
    set_tests_properties(mpi.${case} PROPERTIES TIMEOUT 600 LABELS mpi)
  endforeach()
endif()
