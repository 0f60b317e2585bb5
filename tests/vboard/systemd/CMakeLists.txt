# The systemd virtual board (docs/virtual-board.md, "The systemd board"): the packaged talkface
# installed with apt on a Debian 12 root with systemd as PID 1, in qemu-system-x86_64 (TCG).
# Labelled `vboard` like the other boards (left out of the native stage's run); it needs the
# .deb of the pkg preset (scripts/test.sh's vboard stage makes it first) and fails, never skips,
# when it is missing.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$" AND NOT CMAKE_CROSSCOMPILING)
  set(TALKFACE_VBOARD_PKG_DIR "${PROJECT_SOURCE_DIR}/build/pkg"
      CACHE PATH "Where the systemd board finds talkface_*_amd64.deb (cpack --preset pkg)")
  add_test(NAME vboard_systemd_x86_64
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${TALKFACE_VBOARD_PKG_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(vboard_systemd_x86_64 PROPERTIES LABELS vboard TIMEOUT 2400 RUN_SERIAL TRUE)
endif()
