# The Python module's tests (pytest), one CTest test per file so that they
# run side by side under `ctest -j`. Each runs the build tree's package
# (PYTHONPATH = the build folder, which holds coverwalk/) with the
# interpreter the module was built for; the tests compare with the CLI
# binary named by COVERWALK_BINARY.
file(GLOB coverwalk_pytest_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.py")
foreach(file ${coverwalk_pytest_files})
  get_filename_component(stem "${file}" NAME_WE)
  add_test(NAME python.${stem}
    COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${file}"
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
  set_tests_properties(python.${stem} PROPERTIES
    LABELS python
    TIMEOUT ${COVERWALK_TEST_TIMEOUT}
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;COVERWALK_BINARY=$<TARGET_FILE:coverwalk>;COVERWALK_SOURCE_DIR=${PROJECT_SOURCE_DIR};COVERWALK_CMAKE_COMMAND=${CMAKE_COMMAND};COVERWALK_BUILD_DIR=${PROJECT_BINARY_DIR}")
endforeach()
