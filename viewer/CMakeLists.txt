# fsw_viewer: the server of `fsw view` (web/PROTOCOL.md). It uses the public library only
# (the shared fsw), Boost.Beast for HTTP and WebSocket, TurboJPEG and libpng for the frames;
# the page (web/*.html, *.js, *.css, *.svg) is embedded at build time.
find_package(Boost 1.74 REQUIRED)  # header-only: Asio and Beast
find_package(PNG REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)

file(GLOB FSW_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB FSW_WEB_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/*.html
     ${PROJECT_SOURCE_DIR}/web/*.js ${PROJECT_SOURCE_DIR}/web/*.css ${PROJECT_SOURCE_DIR}/web/*.svg)
add_library(fsw_viewer STATIC ${FSW_VIEWER_SOURCES})
fsw_embed_files(fsw_viewer ${PROJECT_SOURCE_DIR}/cmake/embed_web.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/generated/fsw_web_embedded.cpp
                "Embedding the viewer's page (web/)" ${FSW_WEB_FILES})
target_compile_options(fsw_viewer PRIVATE ${FSW_WARNINGS})
target_include_directories(fsw_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fsw_viewer PUBLIC BOOST_BEAST_USE_STD_STRING_VIEW
                                              BOOST_ASIO_NO_DEPRECATED)
target_link_libraries(fsw_viewer PUBLIC fsw Boost::headers nlohmann_json::nlohmann_json
                                        Threads::Threads
                                 PRIVATE PNG::PNG PkgConfig::TURBOJPEG)
