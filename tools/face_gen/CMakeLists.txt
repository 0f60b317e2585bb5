# talkface-face-gen: the generated default face (assets/CMakeLists.txt runs it at build time).
find_package(nlohmann_json 3 REQUIRED)
add_executable(talkface-face-gen
  canvas.cpp
  face_painter.cpp
  main.cpp
  mouth_shape.cpp
)
target_link_libraries(talkface-face-gen PRIVATE talkface::core talkface::platform_face nlohmann_json::nlohmann_json)
# Beside the other tools, where TALKFACE_HOST_TOOLS_DIR points when cross-compiling.
set_target_properties(talkface-face-gen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
talkface_warnings(talkface-face-gen)
