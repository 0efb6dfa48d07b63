add_subdirectory(fbsched)
