# The plan viewer's browser tests: pytest driving a headless Chromium over
# the DevTools protocol (cdp.py), on plan folders the CLI writes. They use
# the build tree's Python package (graph observations) and PIL (Debian
# python3-pil, with matplotlib) for screenshots. Exit code 77 (no chromium)
# is reported by CTest as skipped.
coverwalk_add_pytest_files(viewer LABELS viewer python SKIP_RETURN_CODE 77)
