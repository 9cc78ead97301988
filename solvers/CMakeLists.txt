# coverwalk::solvers — LP backends, branch-and-cut, postman models, walks.
add_library(coverwalk_solvers INTERFACE)
add_library(coverwalk::solvers ALIAS coverwalk_solvers)
target_link_libraries(coverwalk_solvers INTERFACE coverwalk::core)
