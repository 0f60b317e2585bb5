find_package(benchmark REQUIRED)

# render_bench: GLES2 renderer vs a bare two-texture blend, and the CPU renderer; prints figures.
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE talkface::platform_gl)
talkface_warnings(render_bench)

# lts_bench: letter-to-sound decoding per word (held-out and long words) and model load time.
add_executable(lts_bench lts_bench.cpp)
target_link_libraries(lts_bench PRIVATE talkface::core benchmark::benchmark)
target_compile_definitions(lts_bench PRIVATE TALKFACE_BUILD_ASSETS_DIR="${PROJECT_BINARY_DIR}/assets")
add_dependencies(lts_bench talkface_lts_assets)
talkface_warnings(lts_bench)
