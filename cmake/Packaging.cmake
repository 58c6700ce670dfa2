# `make package` (cd build && cpack -G DEB): one Debian package with the process binaries, the
# boards, the systemd units and the deployment docs. Included last from the top-level
# CMakeLists.txt so every target exists here.

# Process binaries defined by other parts install here when present (ius-control installs
# itself from src/apps).
foreach(program ius-sim ius-perception ius-demo ius-bench)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION bin COMPONENT runtime)
  endif()
endforeach()

# Boards: the processes take --board /usr/share/ius/boards/<name>; relative URDF paths inside
# a board (rtbox uses ../sim/panda.urdf) keep working because the tree is copied as is.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/boards/ DESTINATION share/ius/boards COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/systemd/ius-control.service
              ${PROJECT_SOURCE_DIR}/deploy/systemd/ius-perception.service
              ${PROJECT_SOURCE_DIR}/deploy/systemd/ius-can.service
        DESTINATION lib/systemd/system COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/docs/rt-box.md ${PROJECT_SOURCE_DIR}/docs/command-protocol.md
        DESTINATION share/doc/ius-robot COMPONENT runtime)

set(CPACK_PACKAGE_NAME "ius-robot")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "ius-robot")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Robotic intraoperative ultrasound: RT control over CAN, perception, simulator")
set(CPACK_PACKAGE_CONTACT "ius-robot maintainers <ius-robot@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # runtime library dependencies from dpkg-shlibdeps
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "can-utils, rt-tests, iproute2")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "ius-control (RT control process), the boards (sim and rtbox), systemd units with CPU\n\
 affinity, RT priority and memlock limits, and the RT box set-up guide.")
include(CPack)
