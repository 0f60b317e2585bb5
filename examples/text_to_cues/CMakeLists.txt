# An example of talkface as a library: text to Rhubarb-shaped JSON mouth cues.
# Built against an installed talkface (find_package), from outside its source tree:
#   cmake -S examples/text_to_cues -B /tmp/cues -DCMAKE_PREFIX_PATH=<talkface's install prefix>
cmake_minimum_required(VERSION 3.25)
project(talkface_text_to_cues LANGUAGES CXX)

find_package(talkface 0.1 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(text_to_cues main.cpp)
target_compile_features(text_to_cues PRIVATE cxx_std_20)
target_link_libraries(text_to_cues PRIVATE talkface::core nlohmann_json::nlohmann_json)
