# An example of talkface as a library: a face folder and a text to PNG frames, drawn by the
# core's CPU reference renderer. Built against an installed talkface (find_package), from
# outside its source tree:
#   cmake -S examples/face_to_frames -B /tmp/frames -DCMAKE_PREFIX_PATH=<talkface's install prefix>
# The core reads no files, so this program brings its own JSON (nlohmann-json) and PNG (libpng)
# reading, as any user of the library would.
cmake_minimum_required(VERSION 3.25)
project(talkface_face_to_frames LANGUAGES CXX)

find_package(talkface 0.1 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)

add_executable(face_to_frames main.cpp png_files.cpp)
target_compile_features(face_to_frames PRIVATE cxx_std_20)
target_link_libraries(face_to_frames PRIVATE talkface::core nlohmann_json::nlohmann_json PNG::PNG)
