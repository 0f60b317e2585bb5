# talkface::platform_* — files, display, input. Everything that touches the OS lives here.

# Files: whole reads and atomic writes, errors naming the path.
add_library(talkface_platform_io STATIC io/file_io.cpp)
add_library(talkface::platform_io ALIAS talkface_platform_io)
target_include_directories(talkface_platform_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_platform_io PUBLIC talkface::core)
talkface_warnings(talkface_platform_io)
