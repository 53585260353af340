# fsw_embed_kernels(TARGET DIR): embeds every DIR/*.cl into TARGET at build time. A custom
# command (cmake/embed_kernels.cmake) writes a .cpp in the build tree holding each file's text
# as a raw string literal and defines fsw::opencl::kernelSource(name) (host/opencl/kernels.hpp);
# it re-runs when a .cl file changes, and a new .cl file re-runs CMake (CONFIGURE_DEPENDS).
function(fsw_embed_kernels target dir)
  file(GLOB kernel_files CONFIGURE_DEPENDS ${dir}/*.cl)
  list(SORT kernel_files)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/fsw_kernels_embedded.cpp)
  string(REPLACE ";" "|" kernel_arg "${kernel_files}")
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} "-DKERNEL_FILES=${kernel_arg}" "-DOUTPUT=${out}"
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_kernels.cmake
    DEPENDS ${kernel_files} ${PROJECT_SOURCE_DIR}/cmake/embed_kernels.cmake
    COMMENT "Embedding OpenCL kernels (${dir})"
    VERBATIM)
  target_sources(${target} PRIVATE ${out})
endfunction()
