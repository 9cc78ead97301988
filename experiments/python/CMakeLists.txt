# The Python package `coverwalk`: pybind11 bindings of the pipeline
# (module _coverwalk) and the pure-Python wrapper coverwalk/__init__.py.
#
# The package is assembled in the build tree as ${PROJECT_BINARY_DIR}/
# coverwalk/, so `import coverwalk` works from the build folder (or with
# PYTHONPATH=build from anywhere), and `cmake --install` copies it to
# ${COVERWALK_PYTHON_INSTALL_DIR} under the prefix (Debian's
# lib/python3.X/dist-packages: on sys.path for /usr/local).
set(COVERWALK_PYTHON_PACKAGE_DIR "${PROJECT_BINARY_DIR}/coverwalk")
set(COVERWALK_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/coverwalk"
    CACHE STRING "Where cmake --install puts the Python package, under the prefix")

pybind11_add_module(coverwalk_python MODULE NO_EXTRAS
  config_bindings.cc
  graph_bindings.cc
  module.cc
  plan_bindings.cc
  problem_bindings.cc
  solve_bindings.cc
)
set_target_properties(coverwalk_python PROPERTIES
  OUTPUT_NAME _coverwalk
  LIBRARY_OUTPUT_DIRECTORY "${COVERWALK_PYTHON_PACKAGE_DIR}")
target_link_libraries(coverwalk_python PRIVATE coverwalk::experiments coverwalk_warnings)
target_compile_definitions(coverwalk_python PRIVATE COVERWALK_VERSION="${PROJECT_VERSION}")

# The pure-Python part, copied next to the module at build time.
set(coverwalk_python_sources coverwalk/__init__.py)
set(coverwalk_python_copies)
foreach(source ${coverwalk_python_sources})
  set(copy "${PROJECT_BINARY_DIR}/${source}")
  add_custom_command(OUTPUT "${copy}"
    COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_SOURCE_DIR}/${source}" "${copy}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${source}"
    COMMENT "Copying ${source} into the build tree's Python package")
  list(APPEND coverwalk_python_copies "${copy}")
endforeach()
add_custom_target(coverwalk_python_files ALL DEPENDS ${coverwalk_python_copies})
add_dependencies(coverwalk_python coverwalk_python_files)

install(TARGETS coverwalk_python LIBRARY DESTINATION "${COVERWALK_PYTHON_INSTALL_DIR}")
install(FILES ${coverwalk_python_sources} DESTINATION "${COVERWALK_PYTHON_INSTALL_DIR}")
