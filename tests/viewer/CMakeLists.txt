# The plan viewer's browser tests: pytest driving a headless Chromium over
# the DevTools protocol (cdp.py), on plan folders the CLI writes. They use
# the build tree's Python package (graph observations) and PIL (Debian
# python3-pil, with matplotlib) for screenshots. Exit code 77 (no chromium)
# is reported by CTest as skipped.
file(GLOB coverwalk_viewer_test_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.py")
foreach(file ${coverwalk_viewer_test_files})
  get_filename_component(stem "${file}" NAME_WE)
  add_test(NAME viewer.${stem}
    COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${file}"
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}")
  set_tests_properties(viewer.${stem} PROPERTIES
    LABELS "viewer;python"
    SKIP_RETURN_CODE 77
    TIMEOUT ${COVERWALK_TEST_TIMEOUT}
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;COVERWALK_BINARY=$<TARGET_FILE:coverwalk>;COVERWALK_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
