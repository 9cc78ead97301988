# The Python module's tests (pytest; coverwalk_add_pytest_files in
# tests/CMakeLists.txt): the build tree's package against the CLI binary.
coverwalk_add_pytest_files(python LABELS python)
