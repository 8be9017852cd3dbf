# The Python package `nefsim`: the binding module _nefsim (pybind11, over the run API and the
# frontend's Network) and the package's Python files, laid out in the build tree as they are
# installed, so that PYTHONPATH=<build>/python imports the same package an install does.
#
# Debian's interpreter (/usr/bin/python3, with python3-numpy): the module is built for the
# Python that find_package finds first, so point Python3_EXECUTABLE at another to build for it.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the nefsim module is built for")
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 REQUIRED CONFIG)

set(NEFSIM_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python/nefsim)
pybind11_add_module(_nefsim MODULE
  src/module.cpp
  src/errors.cpp
  src/values.cpp
  src/callables.cpp
  src/node_params.cpp
  src/node_models.cpp
  src/processes.cpp
  src/network.cpp
  src/run.cpp
)
target_include_directories(_nefsim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(_nefsim PRIVATE nefsim_run)
set_target_properties(_nefsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${NEFSIM_PYTHON_BUILD_DIR})

# The package's Python files, with their subpackages (nefsim/nengo/), by path under nefsim/.
file(GLOB_RECURSE NEFSIM_PYTHON_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/nefsim
  ${CMAKE_CURRENT_SOURCE_DIR}/nefsim/*.py)
set(NEFSIM_PYTHON_STAMP ${CMAKE_BINARY_DIR}/python/nefsim.stamp)
set(NEFSIM_PYTHON_COPIES)
set(NEFSIM_PYTHON_SOURCES)
foreach(file IN LISTS NEFSIM_PYTHON_FILES)
  list(APPEND NEFSIM_PYTHON_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/nefsim/${file})
  get_filename_component(dir ${NEFSIM_PYTHON_BUILD_DIR}/${file} DIRECTORY)
  list(APPEND NEFSIM_PYTHON_COPIES COMMAND ${CMAKE_COMMAND} -E make_directory ${dir})
  list(APPEND NEFSIM_PYTHON_COPIES COMMAND ${CMAKE_COMMAND} -E copy
    ${CMAKE_CURRENT_SOURCE_DIR}/nefsim/${file} ${NEFSIM_PYTHON_BUILD_DIR}/${file})
endforeach()
add_custom_command(OUTPUT ${NEFSIM_PYTHON_STAMP}
  ${NEFSIM_PYTHON_COPIES}
  COMMAND ${CMAKE_COMMAND} -E touch ${NEFSIM_PYTHON_STAMP}
  DEPENDS ${NEFSIM_PYTHON_SOURCES}
  COMMENT "Copying the nefsim Python package")
add_custom_target(nefsim_python ALL DEPENDS ${NEFSIM_PYTHON_STAMP} _nefsim)
# nefsim.sweep runs its rows with the nefsim executable, found beside the package.
add_dependencies(nefsim_python nefsim)

# <prefix>/lib/pythonX.Y/site-packages/nefsim, where a prefix's Python packages go (put that
# folder on PYTHONPATH for a prefix Python does not search).
set(NEFSIM_PYTHON_INSTALL_DIR
  lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages
  CACHE PATH "Where the nefsim Python package is installed, relative to the prefix")
install(TARGETS _nefsim LIBRARY DESTINATION ${NEFSIM_PYTHON_INSTALL_DIR}/nefsim)
install(DIRECTORY nefsim/ DESTINATION ${NEFSIM_PYTHON_INSTALL_DIR}/nefsim
  FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)

# The distribution's metadata beside the package, as pip would write it: Nengo finds its
# backends by the entry point group nengo.backends (nengo_bones' --simulator, Nengo GUI), so
# nefsim.nengo.Simulator is found as nengo-ocl's and nengo-loihi's are.
set(NEFSIM_DIST_INFO nefsim-${PROJECT_VERSION}.dist-info)
file(WRITE ${CMAKE_BINARY_DIR}/python/${NEFSIM_DIST_INFO}/METADATA
  "Metadata-Version: 2.1\nName: nefsim\nVersion: ${PROJECT_VERSION}\n"
  "Summary: Spiking neural networks in the Neural Engineering Framework, on a C++ engine\n")
file(WRITE ${CMAKE_BINARY_DIR}/python/${NEFSIM_DIST_INFO}/entry_points.txt
  "[nengo.backends]\nnefsim = nefsim.nengo:Simulator\n")
install(DIRECTORY ${CMAKE_BINARY_DIR}/python/${NEFSIM_DIST_INFO}
  DESTINATION ${NEFSIM_PYTHON_INSTALL_DIR})
