# Stand-in until the appearance core's own CMakeLists lands (it adds
# core/pyramid itself): build only the N pyramid learner.
add_subdirectory(core/pyramid)
