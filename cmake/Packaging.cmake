# `make package` (cd build && cpack -G DEB): three Debian packages (issue 10 item 22).
#   ius-robot             the RT box runtime: ius-control, ius-sim, the boards as conffiles in
#                         /etc/ius/boards, the ius user (sysusers.d), the systemd units of
#                         ius-control and ius-can, the deployment docs;
#   ius-robot-perception  ius-perception and its unit (Open3D; not enabled: deploy/docs/rt-box.md);
#   ius-robot-tools       ius-bench, ius-demo, ius-handeye (Open3D, KDL, OpenCV contrib).
# Included last from the top-level CMakeLists.txt so every target exists here. Files go to
# absolute /etc and /usr/lib paths: install by hand with DESTDIR, or through the packages.

set(IUS_SYSCONF_BOARDS_DIR /etc/ius/boards)

# Process binaries defined by other parts install here when present (ius-control and ius-sim
# install themselves from src/apps, ius-handeye from src/perception/app).
if(TARGET ius-perception)
  install(TARGETS ius-perception RUNTIME DESTINATION bin COMPONENT perception)
endif()
foreach(program ius-demo ius-bench)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION bin COMPONENT tools)
  endif()
endforeach()

# Boards: the RT-box docs say to edit them, so they are conffiles under /etc (dpkg keeps a
# local edit on upgrade and asks). The processes' --board default is /etc/ius/boards/sim
# (common/board_path.hpp); relative URDF paths inside a board (rtbox uses ../sim/panda.urdf)
# keep working because the tree is copied as is.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/boards/ DESTINATION ${IUS_SYSCONF_BOARDS_DIR}
        COMPONENT runtime)
file(GLOB_RECURSE ius_board_files CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/boards
     ${PROJECT_SOURCE_DIR}/boards/*)
list(SORT ius_board_files)
set(ius_conffiles "")
foreach(board_file IN LISTS ius_board_files)
  string(APPEND ius_conffiles "${IUS_SYSCONF_BOARDS_DIR}/${board_file}\n")
endforeach()
set(IUS_DEB_CONTROL_DIR ${PROJECT_BINARY_DIR}/deb-control/runtime)
file(WRITE ${IUS_DEB_CONTROL_DIR}/conffiles "${ius_conffiles}")
foreach(script postinst postrm)
  file(COPY ${PROJECT_SOURCE_DIR}/deploy/debian/${script} DESTINATION ${IUS_DEB_CONTROL_DIR}
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
endforeach()

install(FILES ${PROJECT_SOURCE_DIR}/deploy/sysusers.d/ius.conf DESTINATION /usr/lib/sysusers.d
        COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/systemd/ius-control.service
              ${PROJECT_SOURCE_DIR}/deploy/systemd/ius-can.service
        DESTINATION /lib/systemd/system COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/systemd/ius-perception.service
        DESTINATION /lib/systemd/system COMPONENT perception)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/docs/rt-box.md ${PROJECT_SOURCE_DIR}/docs/command-protocol.md
        DESTINATION share/doc/ius-robot COMPONENT runtime)

set(CPACK_PACKAGE_NAME "ius-robot")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "ius-robot")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Robotic intraoperative ultrasound: RT control over CAN, perception, simulator")
set(CPACK_PACKAGE_CONTACT "ius-robot maintainers <ius-robot@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime perception tools)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # runtime library dependencies from dpkg-shlibdeps
set(ius_same_version "ius-robot (= ${PROJECT_VERSION})")

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME "ius-robot")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "can-utils, rt-tests, iproute2")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA
    "${IUS_DEB_CONTROL_DIR}/conffiles;${IUS_DEB_CONTROL_DIR}/postinst;${IUS_DEB_CONTROL_DIR}/postrm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "The RT box runtime: ius-control (RT control process) and ius-sim (CAN bus simulator), the boards (sim and rtbox) as conffiles in /etc/ius/boards, the ius service user, systemd units confined to that user with CPU affinity, RT priority and memlock limits (enabled by nobody but the operator), and the RT box set-up guide.")

set(CPACK_DEBIAN_PERCEPTION_PACKAGE_NAME "ius-robot-perception")
set(CPACK_DEBIAN_PERCEPTION_PACKAGE_DEPENDS "${ius_same_version}")
set(CPACK_COMPONENT_PERCEPTION_DESCRIPTION
    "The perception process (RGB-D to tissue mesh): ius-perception and its systemd unit. Only the simulated camera source runs the procedure today, so the unit is not enabled (see /usr/share/doc/ius-robot/rt-box.md).")

set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME "ius-robot-tools")
set(CPACK_DEBIAN_TOOLS_PACKAGE_DEPENDS "${ius_same_version}")
set(CPACK_COMPONENT_TOOLS_DESCRIPTION
    "Commissioning and measurement tools: ius-bench (benchmarks, running the ius-sim and ius-control installed beside it), ius-demo (the closed loop on the simulated board) and ius-handeye (camera mount calibration).")
include(CPack)
