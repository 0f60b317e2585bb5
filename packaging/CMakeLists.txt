# Debian packages through CPack: `cpack -G DEB` in a build folder configured with
# CMAKE_INSTALL_PREFIX=/usr (the presets arm64, armhf and pkg do) gives talkface_<version>_<arch>.deb
# with the talkface binary, its data (lexicon, letter-to-sound model, default face: installed by
# assets/), the kiosk's config, systemd unit and udev rules, and maintainer scripts that create
# the kiosk's system user. scripts/build-deb.sh and scripts/ci-cross.sh drive it.

# System files go to the system's own folders when installing to /usr (a package), and stay
# under the prefix otherwise, so that `cmake --install` into /usr/local or a scratch folder never
# writes into /etc or /lib.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_root "")
else()
  set(_root "${CMAKE_INSTALL_PREFIX}")
endif()
set(TALKFACE_INSTALL_CONFDIR "${_root}/etc/talkface")
set(TALKFACE_INSTALL_UNITDIR "${_root}/lib/systemd/system")
set(TALKFACE_INSTALL_UDEVDIR "${_root}/lib/udev/rules.d")
set(_docdir ${CMAKE_INSTALL_DATADIR}/doc/talkface)
set(TALKFACE_PACKAGE_CONTACT "talkface maintainers <maintainers@talkface.invalid>"
    CACHE STRING "Maintainer of the Debian package: Name <address>")

install(FILES talkface.conf DESTINATION ${TALKFACE_INSTALL_CONFDIR})
configure_file(talkface.service ${CMAKE_CURRENT_BINARY_DIR}/talkface.service COPYONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/talkface.service DESTINATION ${TALKFACE_INSTALL_UNITDIR})
install(FILES 60-talkface.rules DESTINATION ${TALKFACE_INSTALL_UDEVDIR})
install(FILES copyright ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${_docdir})
# The config file's reference (talkface.conf points to it).
install(FILES ${PROJECT_SOURCE_DIR}/docs/config.md DESTINATION ${_docdir} OPTIONAL)

# Debian wants the changelog compressed with gzip -9n (no name or time stamp: reproducible).
configure_file(changelog.in ${CMAKE_CURRENT_BINARY_DIR}/changelog @ONLY)
find_program(TALKFACE_GZIP gzip REQUIRED)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz
  COMMAND ${TALKFACE_GZIP} -9n -c ${CMAKE_CURRENT_BINARY_DIR}/changelog > ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz
  DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/changelog
  COMMENT "Compressing the Debian changelog")
add_custom_target(talkface_deb_changelog ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz DESTINATION ${_docdir})
# The manual page, compressed the same way.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/talkface.1.gz
  COMMAND ${TALKFACE_GZIP} -9n -c ${CMAKE_CURRENT_SOURCE_DIR}/talkface.1 > ${CMAKE_CURRENT_BINARY_DIR}/talkface.1.gz
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/talkface.1
  COMMENT "Compressing the manual page")
add_custom_target(talkface_man_page ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/talkface.1.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/talkface.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# --- CPack: one Debian package, the whole install.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME talkface)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
# TALKFACE_PACKAGE_CONTACT (above): the project's role address, never a person's; an integrator
# who rebuilds the package for a product sets their own.
set(CPACK_PACKAGE_CONTACT "${TALKFACE_PACKAGE_CONTACT}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "talking-face kiosk for embedded boards")
# CPack writes the summary as the Description's first line and indents these lines below it.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "A visitor types on a USB keyboard attached to the board; a face
on the board's display says the text, the mouth moving in sync (Noh and
Neumann, Talking Faces). It runs full screen through DRM/KMS and GLES2 with
no display server, started at boot by systemd as the unprivileged user
talkface; a push button on a GPIO line can make it speak.")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
# Absolute destinations (/etc, /lib) need DESTDIR staging rather than a relocated prefix.
set(CPACK_SET_DESTDIR ON)
set(CPACK_STRIP_FILES ON)
# The kiosk's package holds the runtime component only: the core library's headers, archive and
# CMake package (component dev) are for `cmake --install`, not for boards.
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};talkface;runtime;/")

# The architecture is the target's, not the build machine's, when cross-compiling.
if(CMAKE_CROSSCOMPILING)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE armhf)
  else()
    message(FATAL_ERROR "packaging: no Debian architecture known for ${CMAKE_SYSTEM_PROCESSOR}")
  endif()
endif()

# Library dependencies come from dpkg-shlibdeps. Cross, it must look in the target's multiarch
# folders (installed by scripts/install-cross.sh) to find the :arm64 packages that own them.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
if(CMAKE_CROSSCOMPILING AND CMAKE_LIBRARY_ARCHITECTURE)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS
      /lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE})
endif()
# What dpkg-shlibdeps cannot see: the maintainer scripts' adduser, Mesa's GL drivers (loaded by
# libEGL at run time; V3D on a Raspberry Pi, llvmpipe anywhere), the font of the captions, the
# keyboard layouts, and udev, which applies the package's rules (the kiosk user's access to the
# keyboards' hidraw nodes and the gpiochip).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser, libgl1-mesa-dri, fonts-dejavu-core, xkb-data, udev")

set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm
    ${CMAKE_CURRENT_SOURCE_DIR}/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
if(NOT _root STREQUAL "")
  message(STATUS "packaging: CMAKE_INSTALL_PREFIX is ${CMAKE_INSTALL_PREFIX}, not /usr: "
                 "a package built here would look for its data there")
endif()
include(CPack)
