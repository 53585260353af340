# The Python module `fsw` (pybind11): python/src/*.cpp make the extension fsw._fsw, linked
# against the shared library (public API only); python/fsw/__init__.py is the package around it.
# In the build tree both land in build/python/fsw/, so PYTHONPATH=build/python imports it;
# `cmake --install` puts the package into the Python's site-packages under the prefix
# (FSW_PYTHON_INSTALL_DIR, relative to CMAKE_INSTALL_PREFIX).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's Python (with numpy), not whatever python3 comes first on PATH.
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "pybind11 or Python 3 not found: the Python module is not built")
  return()
endif()
message(STATUS "Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), "
               "pybind11 ${pybind11_VERSION}")

file(GLOB FSW_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO (its serial-compilation note on every link) and no strip.
pybind11_add_module(fsw_python MODULE NO_EXTRAS ${FSW_PYTHON_SOURCES})
set(FSW_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fsw)
set_target_properties(fsw_python PROPERTIES OUTPUT_NAME _fsw
                                            LIBRARY_OUTPUT_DIRECTORY ${FSW_PYTHON_PACKAGE_DIR})
target_compile_options(fsw_python PRIVATE ${FSW_WARNINGS})
target_compile_definitions(fsw_python PRIVATE PYBIND11_DETAILED_ERROR_MESSAGES)
target_link_libraries(fsw_python PRIVATE fsw)

# The pure-Python part of the package, copied next to the extension (re-copied on change).
file(GLOB FSW_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fsw/*.py)
foreach(f ${FSW_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${FSW_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

# site-packages relative to the prefix: lib/python3.X/site-packages (the posix_prefix scheme).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', {'base': '', 'platbase': ''}).lstrip('/'))"
  OUTPUT_VARIABLE FSW_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
set(FSW_PYTHON_INSTALL_DIR ${FSW_PYTHON_SITE} CACHE STRING
    "Where `cmake --install` puts the Python package, relative to the prefix")
file(RELATIVE_PATH FSW_PYTHON_RPATH /p/${FSW_PYTHON_INSTALL_DIR}/fsw /p/${CMAKE_INSTALL_LIBDIR})
set_target_properties(fsw_python PROPERTIES INSTALL_RPATH "$ORIGIN/${FSW_PYTHON_RPATH}")
install(TARGETS fsw_python LIBRARY DESTINATION ${FSW_PYTHON_INSTALL_DIR}/fsw)
install(FILES ${FSW_PYTHON_FILES} DESTINATION ${FSW_PYTHON_INSTALL_DIR}/fsw)

if(FSW_BUILD_TESTS)
  # pytest, the whole python/tests suite as one CTest test (label python).
  add_test(NAME python
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES
    LABELS python TIMEOUT 600 RUN_SERIAL TRUE  # its timing test wants the cores
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};FSW_BUILD_DIR=${PROJECT_BINARY_DIR};FSW_CLI=$<TARGET_FILE:fsw-cli>")
endif()
