# The one binary, `talkface`, with git-style subcommands.
add_executable(talkface
  main.cpp
)
target_link_libraries(talkface PRIVATE talkface::core)
talkface_warnings(talkface)
install(TARGETS talkface RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
