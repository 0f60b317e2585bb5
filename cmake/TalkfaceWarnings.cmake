# talkface_warnings(target): the project's warning set, applied per target so that third-party
# code built alongside is not held to it.
function(talkface_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion)
endfunction()

# talkface_host_tool(var name): the path of a build-time tool. Natively it is the target itself;
# when cross-compiling, the same tool from a native build (TALKFACE_HOST_TOOLS_DIR).
function(talkface_host_tool var name)
  if(CMAKE_CROSSCOMPILING)
    if(NOT TALKFACE_HOST_TOOLS_DIR)
      message(FATAL_ERROR "cross-compiling needs TALKFACE_HOST_TOOLS_DIR (a native build's tools/ folder) for ${name}")
    endif()
    set(${var} ${TALKFACE_HOST_TOOLS_DIR}/${name} PARENT_SCOPE)
  else()
    set(${var} $<TARGET_FILE:${name}> PARENT_SCOPE)
  endif()
endfunction()
