add_subdirectory(fbsched)
add_subdirectory(launch)
