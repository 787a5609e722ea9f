# `cmake --install` and the exported package (issue 21): another program finds the engine with
#   find_package(Viaduct REQUIRED)
#   target_link_libraries(app PRIVATE viaduct::eurocode viaduct::engine viaduct::psd)
# The libraries below campaigns (input, engine, psd, eurocode: Debian's Eigen, Spectra, SuiteSparse, FFTW,
# nlohmann-json and OpenMP) are exported; the programs (`viaduct`) are installed to bin/. Headers keep the
# source layout (include/viaduct/engine/…), so `#include "engine/structure.hpp"` reads the same inside and
# outside the project. examples/consumer builds examples/bridge_to_verdict.cpp that way (ctest).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The same names inside the build tree, so code written against the package links here unchanged.
foreach(lib input engine model_file psd eurocode campaigns reports verification)
  add_library(viaduct::${lib} ALIAS viaduct_${lib})
endforeach()

set(viaduct_exported viaduct_input viaduct_engine viaduct_psd viaduct_eurocode)
foreach(t ${viaduct_exported})
  string(REPLACE "viaduct_" "" name ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${name})
endforeach()
set_target_properties(viaduct_suitesparse PROPERTIES EXPORT_NAME suitesparse)

set(VIADUCT_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/viaduct)
set(VIADUCT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Viaduct)
install(TARGETS ${viaduct_exported} viaduct_suitesparse EXPORT ViaductTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(dir input engine psd eurocode)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${VIADUCT_INSTALL_INCLUDEDIR}/${dir}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.inc")
endforeach()
install(TARGETS viaduct RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT ViaductTargets NAMESPACE viaduct:: DESTINATION ${VIADUCT_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ViaductConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/ViaductConfig.cmake
                              INSTALL_DESTINATION ${VIADUCT_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ViaductConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ViaductConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ViaductConfigVersion.cmake
        DESTINATION ${VIADUCT_INSTALL_CMAKEDIR})
