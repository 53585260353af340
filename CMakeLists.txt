cmake_minimum_required(VERSION 3.18)
project(fsw VERSION 2.1.0 LANGUAGES C CXX
        DESCRIPTION "Fourier-domain and pre-integrated shear-warp volume rendering")

# include/fsw/version.hpp is the one place of the version; the project's must agree.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/fsw/version.hpp FSW_HEADER_VERSION
     REGEX "#define FSW_VERSION_STRING")
if(NOT FSW_HEADER_VERSION MATCHES "\"${PROJECT_VERSION}\"")
  message(FATAL_ERROR "include/fsw/version.hpp (${FSW_HEADER_VERSION}) disagrees with the "
                      "project version ${PROJECT_VERSION}")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FSW_BUILD_TESTS "Build the tests" ON)
option(FSW_BUILD_BENCH "Build the benchmarks" ON)
option(FSW_BUILD_PYTHON "Build the Python module (python/; needs pybind11)" ON)
option(FSW_BUILD_MPI "Build fsw-mpi, sort-last rendering over MPI (needs OpenMPI)" ON)
option(FSW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FSW_SANITIZE_THREAD "Build with ThreadSanitizer (the thread-rule tests)" OFF)

include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

if(FSW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FSW_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# ---- dependencies (Debian 12 packages; see scripts/install-deps.sh) ----
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3 fftw3f)
# FFTW's thread libraries ship without pkg-config files.
find_library(FFTW3_THREADS_LIBRARY fftw3_threads REQUIRED)
find_library(FFTW3F_THREADS_LIBRARY fftw3f_threads REQUIRED)
# Debian 12's OpenImageIOConfig.cmake requires /usr/include/opencv4: use pkg-config.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# Imath's half (IEEE binary16): the lean Fourier frame's k-derivative.
pkg_check_modules(IMATH REQUIRED IMPORTED_TARGET Imath)
# Debian 12's NIFTIConfig.cmake points at /usr/lib/libznz.so.3.0.0, which does not exist:
# find nifticlib by hand.
find_path(NIFTI_INCLUDE_DIR nifti1_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI_IO_LIBRARY niftiio REQUIRED)
find_library(NIFTI_ZNZ_LIBRARY znz REQUIRED)
# Debian 12's TeemConfig.cmake points into its build tree: find Teem by hand.
find_path(TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
find_library(TEEM_LIBRARY teem REQUIRED)
# GDCM (DICOM series, host/io/read_dicom.cpp): Debian 12's GDCMConfig.cmake imports every
# gdcm* tool of libgdcm-tools and warns about each missing executable on every configure when
# only libgdcm-dev is installed: find its headers and libraries by hand.
find_path(GDCM_INCLUDE_DIR gdcmImageReader.h PATH_SUFFIXES gdcm-3.0 REQUIRED)
find_library(GDCM_MSFF_LIBRARY gdcmMSFF REQUIRED)
find_library(GDCM_DSED_LIBRARY gdcmDSED REQUIRED)
find_library(GDCM_DICT_LIBRARY gdcmDICT REQUIRED)
find_library(GDCM_COMMON_LIBRARY gdcmCommon REQUIRED)
set(GDCM_LIBRARIES ${GDCM_MSFF_LIBRARY} ${GDCM_DSED_LIBRARY} ${GDCM_DICT_LIBRARY}
    ${GDCM_COMMON_LIBRARY})
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
# OpenCL: the ICD loader (ocl-icd) and the C/C++ headers; PoCL is the CPU driver used in CI.
find_package(OpenCL 1.2 REQUIRED)
# clFFT: Debian's clFFTConfig.cmake works (imported target clFFT); fall back to find_library.
find_package(clFFT CONFIG QUIET)
if(TARGET clFFT)
  set(FSW_CLFFT_LIBRARY clFFT)
else()
  find_library(FSW_CLFFT_LIBRARY clFFT REQUIRED)
endif()

set(FSW_WARNINGS -Wall -Wextra)

# ---- library ----
# One set of objects, compiled once with hidden visibility, makes two libraries:
#   fsw          the shared library users link: exports only what include/fsw/ declares
#                (FSW_API, fsw/export.hpp) and, by cmake/fsw.map, nothing outside fsw::;
#   fsw_internal a static library of the same objects for the tests and benchmarks, which
#                reach internals (host/); not installed.
# Research code (the thesis's experiments, host/research/) is the static fsw_research, linked
# by tests and benchmarks only.
file(GLOB_RECURSE FSW_LIB_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/host/*.cpp)
list(FILTER FSW_LIB_SOURCES EXCLUDE REGEX "/host/(cli|research|mpi)/")
file(GLOB FSW_RESEARCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/research/*.cpp)

set(FSW_PRIVATE_DEPS PkgConfig::FFTW3 ${FFTW3_THREADS_LIBRARY} ${FFTW3F_THREADS_LIBRARY}
    PkgConfig::OIIO PkgConfig::IMATH ${NIFTI_IO_LIBRARY} ${NIFTI_ZNZ_LIBRARY} ${TEEM_LIBRARY} ${GDCM_LIBRARIES}
    ZLIB::ZLIB
    nlohmann_json::nlohmann_json TBB::tbb OpenCL::OpenCL ${FSW_CLFFT_LIBRARY})

add_library(fsw_objects OBJECT ${FSW_LIB_SOURCES})
set_target_properties(fsw_objects PROPERTIES CXX_VISIBILITY_PRESET hidden
                                             VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(fsw_objects
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/host ${TEEM_INCLUDE_DIR} ${NIFTI_INCLUDE_DIR})
# GDCM's headers as system headers: their own warnings are not fsw's.
target_include_directories(fsw_objects SYSTEM PRIVATE ${GDCM_INCLUDE_DIR})
target_compile_options(fsw_objects PRIVATE ${FSW_WARNINGS})
# The AVX2 loops and the portable loops compute the same values operation for operation
# (tests/render/common/test_simd.cpp); a build for a CPU with FMA (-march=native) must not fuse
# them.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(fsw_objects PRIVATE -ffp-contract=off)
endif()
target_link_libraries(fsw_objects PUBLIC Threads::Threads PRIVATE ${FSW_PRIVATE_DEPS})
# OpenCL backend: kernels/*.cl embedded at build time.
include(FswEmbed)
fsw_embed_kernels(fsw_objects ${CMAKE_CURRENT_SOURCE_DIR}/kernels)

add_library(fsw SHARED $<TARGET_OBJECTS:fsw_objects>)
add_library(fsw::fsw ALIAS fsw)
set_target_properties(fsw PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                     EXPORT_NAME fsw)
target_include_directories(fsw PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fsw PUBLIC Threads::Threads PRIVATE ${FSW_PRIVATE_DEPS})
target_link_options(fsw PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cmake/fsw.map")
set_target_properties(fsw PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/fsw.map)

add_library(fsw_internal STATIC $<TARGET_OBJECTS:fsw_objects>)
target_include_directories(fsw_internal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                               ${CMAKE_CURRENT_SOURCE_DIR}/host)
target_link_libraries(fsw_internal PUBLIC Threads::Threads ${FSW_PRIVATE_DEPS})

add_library(fsw_research STATIC ${FSW_RESEARCH_SOURCES})
target_compile_options(fsw_research PRIVATE ${FSW_WARNINGS})
target_link_libraries(fsw_research PUBLIC fsw_internal)

# ---- the viewer's server (fsw view): viewer/ and the page in web/ ----
add_subdirectory(viewer)

# ---- command-line tool ----
file(GLOB FSW_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/cli/*.cpp)
add_executable(fsw-cli ${FSW_CLI_SOURCES})
set_target_properties(fsw-cli PROPERTIES OUTPUT_NAME fsw)
target_compile_options(fsw-cli PRIVATE ${FSW_WARNINGS})
# The tool uses the public API only (the shared library), as any user program would.
target_include_directories(fsw-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/host/cli)
target_link_libraries(fsw-cli PRIVATE fsw fsw_viewer CLI11::CLI11 nlohmann_json::nlohmann_json)

# ---- fsw-mpi: sort-last parallel rendering over MPI (Debian openmpi-bin, libopenmpi-dev) ----
# The public API only, with fsw render's option parsing (host/cli) compiled in.
if(FSW_BUILD_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_executable(fsw-mpi host/mpi/main.cpp host/mpi/collective.cpp host/mpi/direct_send.cpp
                         host/cli/render_command.cpp host/cli/volume_options.cpp)
  target_compile_options(fsw-mpi PRIVATE ${FSW_WARNINGS})
  target_include_directories(fsw-mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/host/cli
                                             ${CMAKE_CURRENT_SOURCE_DIR}/host/mpi)
  target_link_libraries(fsw-mpi PRIVATE fsw MPI::MPI_CXX CLI11::CLI11 nlohmann_json::nlohmann_json)
  install(TARGETS fsw-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---- benchmarks ----
if(FSW_BUILD_BENCH)
  file(GLOB FSW_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  # fsw-bench volpack compares with Lacroute's VolPack (Debian libvolpack1-dev); without it
  # that subcommand is left out.
  find_path(VOLPACK_INCLUDE_DIR volpack.h)
  find_library(VOLPACK_LIBRARY volpack)
  if(NOT VOLPACK_INCLUDE_DIR OR NOT VOLPACK_LIBRARY)
    message(STATUS "VolPack not found: fsw-bench without the volpack subcommand")
    list(FILTER FSW_BENCH_SOURCES EXCLUDE REGEX "/bench/volpack_[^/]*\\.cpp$")
  endif()
  add_executable(fsw-bench ${FSW_BENCH_SOURCES})
  if(VOLPACK_INCLUDE_DIR AND VOLPACK_LIBRARY)
    target_include_directories(fsw-bench SYSTEM PRIVATE ${VOLPACK_INCLUDE_DIR})
    target_link_libraries(fsw-bench PRIVATE ${VOLPACK_LIBRARY})
  endif()
  target_compile_options(fsw-bench PRIVATE ${FSW_WARNINGS})
  # testing/renderer_traits.hpp: the CPU-against-OpenCL comparison the tests share.
  target_include_directories(fsw-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fsw-bench PRIVATE fsw_research CLI11::CLI11 nlohmann_json::nlohmann_json)
endif()

# ---- tests ----
if(FSW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- Python module ----
if(FSW_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# ---- install: headers, library, CMake package, pkg-config ----
include(CMakePackageConfigHelpers)
install(TARGETS fsw EXPORT fswTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS fsw-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/fsw DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fswTargets NAMESPACE fsw:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fsw)
configure_package_config_file(cmake/fswConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fswConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fsw)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fswConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fswConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/fswConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fsw)
file(RELATIVE_PATH FSW_PC_REL_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(cmake/fsw.pc.in ${CMAKE_CURRENT_BINARY_DIR}/fsw.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fsw.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
