# Files embedded in a target at build time, by a generator script run in script mode.
#
# fsw_embed_files(TARGET SCRIPT OUTPUT COMMENT FILE...): a custom command runs
# `cmake -DFILES=a|b|... -DOUTPUT=OUTPUT -P SCRIPT` whenever a file or the script changes and
# adds OUTPUT (a .cpp) to TARGET's sources.
#
# fsw_embed_kernels(TARGET DIR): every DIR/*.cl through cmake/embed_kernels.cmake (each file's
# text as a raw string literal; fsw::opencl::kernelSource(name), host/opencl/kernels.hpp). A new
# .cl file re-runs CMake (CONFIGURE_DEPENDS). The viewer's page goes through the same function
# with cmake/embed_web.cmake (bytes, viewer/assets.hpp).
function(fsw_embed_files target script output comment)
  set(files ${ARGN})
  list(SORT files)
  string(REPLACE ";" "|" files_arg "${files}")
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} "-DFILES=${files_arg}" "-DOUTPUT=${output}" -P ${script}
    DEPENDS ${files} ${script}
    COMMENT "${comment}"
    VERBATIM)
  target_sources(${target} PRIVATE ${output})
endfunction()

function(fsw_embed_kernels target dir)
  file(GLOB kernel_files CONFIGURE_DEPENDS ${dir}/*.cl)
  fsw_embed_files(${target} ${PROJECT_SOURCE_DIR}/cmake/embed_kernels.cmake
                  ${CMAKE_CURRENT_BINARY_DIR}/generated/fsw_kernels_embedded.cpp
                  "Embedding OpenCL kernels (${dir})" ${kernel_files})
endfunction()
