# The installed package: the public headers, the static libraries and
# <prefix>/lib/cmake/nefsim, so that another CMake project builds against it with
#   find_package(nefsim REQUIRED)
#   target_link_libraries(app PRIVATE nefsim::nefsim)
# (docs/cpp-api.md). The nefsim executable and the plot package are installed by frontend/.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The umbrella target; the executable already has the name nefsim.
add_library(nefsim_library INTERFACE)
target_link_libraries(nefsim_library INTERFACE nefsim_core nefsim_models nefsim_frontend nefsim_backends nefsim_run)
set_target_properties(nefsim_library PROPERTIES EXPORT_NAME nefsim)
foreach(part core models frontend backends run)
  set_target_properties(nefsim_${part} PROPERTIES EXPORT_NAME ${part})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${part}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()

install(TARGETS nefsim_core nefsim_models nefsim_frontend nefsim_backends nefsim_run nefsim_library
        EXPORT nefsimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(NEFSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/nefsim)
install(EXPORT nefsimTargets NAMESPACE nefsim:: DESTINATION ${NEFSIM_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/nefsimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/nefsimConfig.cmake INSTALL_DESTINATION ${NEFSIM_CMAKE_DIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/nefsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nefsimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/nefsimConfigVersion.cmake
        DESTINATION ${NEFSIM_CMAKE_DIR})
