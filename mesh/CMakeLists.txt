# sdfdem_mesh: the triangle-mesh code both tools share. Import (assimp; STEP and IGES through
# OpenCASCADE), preparation (orientation repair, inversion), diagnosis, exact point–triangle
# distances through CGAL's AABB tree, and the two signs (pseudonormals, winding number).
# CGAL, assimp and OpenCASCADE stay inside this library.
# minizip and pugixml (Debian libminizip-dev, libpugixml-dev: the zip and XML libraries assimp
# itself uses): the 3MF package check.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)
find_package(pugixml REQUIRED)

add_library(sdfdem_mesh STATIC
  mesh_import.cpp
  ply_check.cpp
  off_check.cpp
  file_extension.cpp
  gltf_check.cpp
  threemf_check.cpp
  cad_format.cpp
  angle_spec.cpp
  mesh_diagnosis.cpp
  orientation_repair.cpp
  mesh_preparation.cpp
  self_intersections.cpp
  mesh_distance.cpp
  pseudonormal_sign.cpp
  winding_number.cpp
  leaf_nearest.cpp)
target_link_libraries(sdfdem_mesh
  PUBLIC sdfdem_core Eigen3::Eigen
  PRIVATE assimp::assimp CGAL::CGAL TBB::tbb nlohmann_json::nlohmann_json PkgConfig::MINIZIP
          pugixml::pugixml
          sdfdem_warnings)

# STEP and IGES through OpenCASCADE (Debian libocct-*-dev, 7.6): optional, on by default. Without
# it mesh2sdf still recognises STEP/IGES files and says how to get a build that reads them.
option(SDFDEM_WITH_OPENCASCADE "Read STEP/IGES in mesh2sdf (OpenCASCADE)" ON)
set(SDFDEM_HAVE_OPENCASCADE OFF)
if(SDFDEM_WITH_OPENCASCADE)
  # OpenCASCADE's config adds its own compile definitions (OCC_CONVERT_SIGNALS, HAVE_TK, ...)
  # to the calling directory; they are not ours, so they are put back as they were.
  get_directory_property(_sdfdem_defs COMPILE_DEFINITIONS)
  # No version in the call: the config's version check is ExactVersion (7.6 rejects 7.6.3).
  # DataExchange's targets refer to Visualization's and ApplicationFramework's, which must be
  # loaded too (only the toolkits below are linked).
  find_package(OpenCASCADE CONFIG QUIET
    COMPONENTS FoundationClasses ModelingData ModelingAlgorithms Visualization
               ApplicationFramework DataExchange)
  set_directory_properties(PROPERTIES COMPILE_DEFINITIONS "${_sdfdem_defs}")
  set(OpenCASCADE_VERSION
    "${OpenCASCADE_MAJOR_VERSION}.${OpenCASCADE_MINOR_VERSION}.${OpenCASCADE_MAINTENANCE_VERSION}")
  set(_sdfdem_occt_toolkits
    TKernel TKMath TKG2d TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKShHealing TKMesh
    TKXSBase TKSTEPBase TKSTEP TKIGES
    # the tests and the gear-die generator also build solids and write assemblies
    TKPrim TKBO TKBool TKSTEPAttr TKSTEP209 TKXCAF TKXDESTEP TKLCAF TKCAF TKCDF)
  set(_sdfdem_occt_ok ${OpenCASCADE_FOUND})
  if(NOT OpenCASCADE_MAJOR_VERSION EQUAL 7 OR OpenCASCADE_MINOR_VERSION LESS 6)
    set(_sdfdem_occt_ok FALSE)  # 7.6 and 7.7 have the toolkits and API used here
  endif()
  foreach(tk IN LISTS _sdfdem_occt_toolkits)
    if(NOT TARGET ${tk})
      set(_sdfdem_occt_ok FALSE)
    endif()
  endforeach()
  set(_sdfdem_occt_found "")
  if(OpenCASCADE_FOUND AND NOT _sdfdem_occt_ok)
    set(_sdfdem_occt_found " (found ${OpenCASCADE_VERSION} without all of them)")
  endif()
  if(_sdfdem_occt_ok)
    # Global, so that tests/ can build solids and write STEP with the same toolkits.
    set_target_properties(${_sdfdem_occt_toolkits} PROPERTIES IMPORTED_GLOBAL TRUE)
    add_library(sdfdem_opencascade INTERFACE)
    target_include_directories(sdfdem_opencascade SYSTEM INTERFACE ${OpenCASCADE_INCLUDE_DIR})
    target_link_libraries(sdfdem_opencascade INTERFACE
      TKernel TKMath TKG2d TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKShHealing TKMesh
      TKXSBase TKSTEPBase TKSTEP TKIGES)
    target_sources(sdfdem_mesh PRIVATE cad_reader.cpp cad_tessellation.cpp cad_import.cpp)
    target_link_libraries(sdfdem_mesh PRIVATE sdfdem_opencascade)
    target_compile_definitions(sdfdem_mesh PRIVATE SDFDEM_HAVE_OPENCASCADE)
    set(SDFDEM_HAVE_OPENCASCADE ON)
    message(STATUS "mesh2sdf: STEP/IGES through OpenCASCADE ${OpenCASCADE_VERSION}")
  else()
    message(WARNING
      "mesh2sdf: OpenCASCADE 7.6 or 7.7 (with the STEP, IGES and meshing toolkits) was not "
      "found${_sdfdem_occt_found}, so "
      "this build cannot read STEP or IGES files (it says so when given one). To read them: "
      "apt-get install libocct-data-exchange-dev libocct-modeling-algorithms-dev "
      "libocct-modeling-data-dev libocct-foundation-dev (scripts/install-deps does), then "
      "configure again. -DSDFDEM_WITH_OPENCASCADE=OFF silences this warning.")
  endif()
else()
  message(STATUS "mesh2sdf: STEP/IGES off (SDFDEM_WITH_OPENCASCADE=OFF)")
endif()
# tests/ builds the CAD tests only when the build reads CAD.
set(SDFDEM_HAVE_OPENCASCADE ${SDFDEM_HAVE_OPENCASCADE} PARENT_SCOPE)

