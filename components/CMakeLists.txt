# SPDX-License-Identifier: Apache-2.0
add_subdirectory(common)
add_subdirectory(fbsched)
add_subdirectory(launch)
add_subdirectory(plant)
add_subdirectory(executor)
add_subdirectory(scheduler)
add_subdirectory(logger)
add_subdirectory(watch)
