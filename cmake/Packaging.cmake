# Install rules and the Debian package (README.md, "Install").
#   cmake --install build --prefix P   → P/bin/{mesh2sdf,sdfcheck,sdfdem,sdfdem-workspace,make_step,
#                                                sdfdem-paraview-view},
#                                          P/share/sdfdem/{scenarios,geometries,make-grids},
#                                          P/share/doc/sdfdem/ (README and docs/),
#                                          P/lib/python3/dist-packages/sdfdem (docs/python.md)
#   cd build && cpack                  → sdfdem_VERSION_amd64.deb, installing under /usr
# The installed programs read nothing from the source tree; sdfdem-workspace DIR copies the
# scenarios into DIR and makes the grids they point at (DIR/out/grids) with the installed
# mesh2sdf, so that the shipped scenarios run from DIR as they do from a clone.
include(GNUInstallDirs)

set(_sdfdem_programs mesh2sdf sdfcheck sdfdem)
if(TARGET make_step)
  list(APPEND _sdfdem_programs make_step)
endif()
install(TARGETS ${_sdfdem_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/sdfdem-workspace DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/paraview-view DESTINATION ${CMAKE_INSTALL_BINDIR}
        RENAME sdfdem-paraview-view)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/make-grids
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sdfdem)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_SOURCE_DIR}/geometries
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sdfdem
        PATTERN "make" EXCLUDE PATTERN "*.cpp" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The Python package where Debian's python3 finds it (/usr/lib/python3/dist-packages).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/sdfdem DESTINATION lib/python3/dist-packages
        PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The .deb: its dependencies are the runtime packages of the libraries the programs link
# (dpkg-shlibdeps reads them off the binaries), plus the font the pictures are drawn in.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME sdfdem)
set(CPACK_PACKAGE_VENDOR "sdfdem")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Signed-distance die models and a DEM solver for powder die filling")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "sdfdem developers <sdfdem@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "python3-numpy, python3-h5py, python3-matplotlib, python3-paraview, xvfb, xauth")
set(CPACK_PACKAGE_DESCRIPTION
    "mesh2sdf turns die CAD into exact narrow-band signed distance grids (OpenVDB level sets), sdfcheck checks them, and sdfdem runs spheres against them as walls to show how powder fills a die.")
include(CPack)
