# Test FMUs first: the suites load them from build/fmus.
add_subdirectory(fmus)
add_subdirectory(fmi_master)
