# The virtual board (docs/virtual-board.md): talkface run --display kms on vkms, with a uhid
# keyboard and a gpio-sim button, in Debian's kernel under qemu-system (TCG). Labelled `vboard`
# and left out of scripts/test.sh's run (-LE vboard): it takes minutes, not seconds. Run it with
#   ctest --test-dir BUILD -L vboard --output-on-failure
# It fails, never skips, when qemu, the kernel packages or a build output are missing
# (tests/vboard/install.sh installs the packages).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$" AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME vboard_x86_64
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh x86_64 ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/x86_64)
  # The atomic boot only: the legacy KMS path is proven on the aarch64 board (the same code), and
  # a second boot here costs a minute and a half of CI (docs/virtual-board.md).
  set_tests_properties(vboard_x86_64 PROPERTIES LABELS vboard TIMEOUT 1800 RUN_SERIAL TRUE
                       ENVIRONMENT VBOARD_KMS_APIS=atomic)
endif()
# The arm64 cross build boots its talkface on Debian's arm64 kernel under qemu-system-aarch64.
# run.sh is a host script: it runs as it is, not through CMAKE_CROSSCOMPILING_EMULATOR (which
# CTest adds only to commands naming an executable target).
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  add_test(NAME vboard_aarch64
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh aarch64 ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/aarch64)
  set_tests_properties(vboard_aarch64 PROPERTIES LABELS vboard TIMEOUT 2400 RUN_SERIAL TRUE)
endif()
# The lip-sync check's timeline (sync_timeline.py) on recordings made by hand: seconds, no board,
# so in the ordinary run.
add_test(NAME vboard_sync_timeline COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_sync_timeline.py)
set_tests_properties(vboard_sync_timeline PROPERTIES TIMEOUT 120)
# The packaged unit on a Debian root with systemd as PID 1 (x86-64 builds only): systemd/.
add_subdirectory(systemd)
