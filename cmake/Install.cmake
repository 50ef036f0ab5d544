include(CMakePackageConfigHelpers)
install(TARGETS stickslip_physics stickslip_structures stickslip_solvers stickslip_io stickslip
        EXPORT stickslipTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(layer lib structures solvers io)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/stickslip DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(EXPORT stickslipTargets NAMESPACE stickslip:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stickslip)
# The build tree is a package too: find_package(stickslip) with CMAKE_PREFIX_PATH (or
# stickslip_DIR) set to the build directory.
export(EXPORT stickslipTargets NAMESPACE stickslip:: FILE ${PROJECT_BINARY_DIR}/stickslipTargets.cmake)
configure_package_config_file(cmake/stickslipConfig.cmake.in
  ${PROJECT_BINARY_DIR}/stickslipConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stickslip)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/stickslipConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/stickslipConfig.cmake ${PROJECT_BINARY_DIR}/stickslipConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stickslip)
