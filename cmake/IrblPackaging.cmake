# Debian packages of the flight module: `make package` -> build/<preset>/irbl-flight_*.deb
# for amd64 (release), arm64 (aarch64) and armhf (armhf). One component, "flight": the flight
# binaries, the default config (a conffile), the systemd unit and the docs. The development files
# (libirbl_core.a, headers, CMake config) stay out of it: the target runs the flight stack only.
#
# Depends are explicit per architecture instead of dpkg-shlibdeps: dpkg-shlibdeps resolves a
# cross binary's libraries to the *-cross host packages (libc6-arm64-cross), which do not exist on
# the board. scripts/check-packages.sh checks the list against every ELF's NEEDED entries and
# GLIBC_ symbol versions, and cross-checks the amd64 list with dpkg-shlibdeps.
set(IRBL_PACKAGED_PROGRAMS irbl-flight irbl-selfcheck irbl-logconv irbl-odom-send)
set(IRBL_PACKAGED_TARGETS "")
foreach(p ${IRBL_PACKAGED_PROGRAMS})
  if(TARGET ${p})
    install(TARGETS ${p} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT flight)
    list(APPEND IRBL_PACKAGED_TARGETS ${p})
  endif()
endforeach()
# `cmake --build --target irbl_package_binaries` builds exactly what the package holds.
add_custom_target(irbl_package_binaries DEPENDS ${IRBL_PACKAGED_TARGETS})

install(FILES ${PROJECT_SOURCE_DIR}/deploy/flight.toml DESTINATION /etc/irbl COMPONENT flight)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/irbl-flight.service DESTINATION /lib/systemd/system COMPONENT flight)
# Debian policy: /usr/share/doc/<package>/changelog.gz, compressed with gzip -9n (reproducible).
execute_process(COMMAND gzip -9nc ${PROJECT_SOURCE_DIR}/deploy/changelog
                OUTPUT_FILE ${CMAKE_BINARY_DIR}/deploy-changelog.gz)
install(FILES ${CMAKE_BINARY_DIR}/deploy-changelog.gz DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/irbl-flight
        RENAME changelog.gz COMPONENT flight)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/README.deploy.md ${PROJECT_SOURCE_DIR}/deploy/copyright
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/irbl-flight COMPONENT flight)

# Debian architecture of the target.
if(IRBL_TARGET_ARCH MATCHES "^(x86_64|AMD64|amd64)$")
  set(IRBL_DEB_ARCH amd64)
elseif(IRBL_TARGET_ARCH MATCHES "^(aarch64|arm64)$")
  set(IRBL_DEB_ARCH arm64)
elseif(IRBL_TARGET_ARCH MATCHES "^armv7")
  set(IRBL_DEB_ARCH armhf)
else()
  set(IRBL_DEB_ARCH ${IRBL_TARGET_ARCH})
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME irbl-flight)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "iRBL flight module maintainers <flight@irbl.example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "iRBL flight module: communication-free multi-UAV coordination")
set(CPACK_PACKAGE_DESCRIPTION "Real-time flight binary of the iRBL multi-UAV coordination method,
with its default configuration (/etc/irbl/flight.toml), the systemd unit
irbl-flight.service (RT limits, watchdog) and a preflight self-test.")
set(CPACK_PACKAGE_FILE_NAME irbl-flight_${PROJECT_VERSION}_${IRBL_DEB_ARCH})
set(CPACK_OUTPUT_FILE_PREFIX ${CMAKE_BINARY_DIR}/package)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL flight)
set(CPACK_COMPONENTS_GROUPING ALL_COMPONENTS_IN_ONE)
set(CPACK_DEBIAN_PACKAGE_NAME irbl-flight)
set(CPACK_DEBIAN_FILE_NAME ${CPACK_PACKAGE_FILE_NAME}.deb)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${IRBL_DEB_ARCH})
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS OFF)
# GCC 12 runtime (bookworm): libstdc++6 >= 12 for GLIBCXX_3.4.30; libc6 >= 2.36, bookworm's glibc,
# which the binaries are built against on every architecture (they use GLIBC_2.35 symbols; the
# newest one used is checked against this by scripts/check-packages.sh).
set(IRBL_DEB_LIBC_MIN 2.36)  # not a cache entry: a stale cache must not keep an old minimum
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6 (>= ${IRBL_DEB_LIBC_MIN}), libgcc-s1 (>= 3.0), libstdc++6 (>= 12)")
# irbl-flight links libpcap where the pcap replay backend is built (--hal replay --lidar; the
# host build: the cross sysroots carry no libpcap, so the ARM packages do not need it).
if(TARGET irbl_hal_replay_pcap)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", libpcap0.8 (>= 1.5.1)")
endif()
# libsodium: the signed odometry messages (host builds; the cross sysroots have none).
if(TARGET irbl_hal_odometry_auth)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", libsodium23 (>= 1.0.18)")
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/deploy/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
