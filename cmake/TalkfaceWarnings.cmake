# talkface_warnings(target): the project's warning set, applied per target so that third-party
# code built alongside is not held to it.
function(talkface_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion)
  # GCC 12 (Debian 12's) warns of an overlapping memcpy wherever a one-character literal is
  # copied into a std::string ("u" + s, s = "u"): its bug 105329, a false positive of
  # -Wrestrict in libstdc++'s inlined code, four places in this tree.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
     AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 14)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
endfunction()

# talkface_host_tool(var name): the path of a build-time tool. Natively it is the target itself;
# when cross-compiling, or whenever TALKFACE_HOST_TOOLS_DIR is set (the sanitizer preset), the
# same tool from a native build there, which tools/ then does not build. The tool is also declared as an IMPORTED executable of the
# same name, so that an asset rule's `DEPENDS <name>` means "re-run when the tool changes" in
# both builds, and never builds (or waits for) a target binary that the build machine cannot run.
function(talkface_host_tool var name)
  if(CMAKE_CROSSCOMPILING OR TALKFACE_HOST_TOOLS_DIR)
    if(NOT TALKFACE_HOST_TOOLS_DIR)
      message(FATAL_ERROR "cross-compiling needs TALKFACE_HOST_TOOLS_DIR (a native build's tools/ folder) for ${name}")
    endif()
    # A native build puts some tools in sub-folders (tools/lts_train/...): search the tree.
    file(GLOB_RECURSE _found LIST_DIRECTORIES false ${TALKFACE_HOST_TOOLS_DIR}/${name})
    list(FILTER _found EXCLUDE REGEX "/CMakeFiles/")
    if(NOT _found)
      message(FATAL_ERROR "host tool ${name} not found under TALKFACE_HOST_TOOLS_DIR="
                          "${TALKFACE_HOST_TOOLS_DIR}: build the native tools first (the release preset, or scripts/cross-build.sh)")
    endif()
    list(GET _found 0 _tool)
    if(NOT TARGET ${name})
      add_executable(${name} IMPORTED GLOBAL)
      set_target_properties(${name} PROPERTIES IMPORTED_LOCATION ${_tool})
    endif()
    set(${var} ${_tool} PARENT_SCOPE)
  else()
    set(${var} $<TARGET_FILE:${name}> PARENT_SCOPE)
  endif()
endfunction()
