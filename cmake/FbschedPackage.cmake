# SPDX-License-Identifier: Apache-2.0
# Debian packages with CPack: `cpack -G DEB` in a build directory (after building
# it) writes two packages from the install rules (cmake/FbschedInstall.cmake):
#   fbsched_<version>_<arch>.deb      the programs, data, deployments and docs
#                                     (every install component but devel);
#   fbsched-dev_<version>_<arch>.deb  headers, static libraries, the CMake package
#                                     and fbsched.pc (component devel).
# Both install under /usr. The runtime package's Depends are computed by
# dpkg-shlibdeps (package dpkg-dev) from the programs' shared libraries: the
# Fast DDS, Cyclone DDS, yaml-cpp and fuzzylite runtime libraries and libc/libstdc++.
# The dev package depends on the runtime package of the same version and on the
# -dev packages that fbschedConfig.cmake finds.
#
# Included at the end of the top-level CMakeLists.txt, once every install rule
# exists, so that components added later (a Python module, say) land in the
# runtime package without this file knowing them.
set(CPACK_PACKAGE_NAME "fbsched")
set(CPACK_PACKAGE_VENDOR "fbsched")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Feedback scheduling for resource-constrained embedded control systems, on DDS")
set(CPACK_PACKAGE_DESCRIPTION
    "fbsched keeps the CPU utilisation of a small processor shared by control tasks at a set\n\
point by rescaling their sampling periods (fuzzy feedback scheduling, Xia et al. 2008). It\n\
simulates the case study in one process, or runs it as plant, executor, scheduler and\n\
logger processes over Fast DDS and Cyclone DDS (fbsched-launch).")
set(CPACK_PACKAGE_CONTACT "fbsched maintainers <fbsched@localhost>")
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
set(CPACK_PACKAGE_INSTALL_DIRECTORY "fbsched")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
# Packages land in <build>/packages, away from the build's own files.
set(CPACK_PACKAGE_DIRECTORY "${PROJECT_BINARY_DIR}/packages")
set(CPACK_GENERATOR "DEB")
set(CPACK_SOURCE_GENERATOR "TGZ")
set(CPACK_SOURCE_IGNORE_FILES "/\\\\.git/" "/build/" "/results/")

set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_GROUPING ONE_PER_GROUP)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CPACK_PACKAGE_CONTACT}")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://github.com/fbsched/fbsched")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)

# Per package (the group names, upper case).
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME "fbsched")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION "science")
# The plotting script (share/fbsched/tools/plot.py) needs these; the programs do not.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SUGGESTS "python3, python3-numpy, python3-matplotlib")
set(CPACK_DEBIAN_DEVEL_PACKAGE_NAME "fbsched-dev")
set(CPACK_DEBIAN_DEVEL_PACKAGE_SECTION "libdevel")
set(CPACK_DEBIAN_DEVEL_PACKAGE_SHLIBDEPS OFF)
set(_fbsched_dev_depends "fbsched (= ${PROJECT_VERSION})" "libeigen3-dev" "libyaml-cpp-dev"
    "libfuzzylite-dev" "pkg-config")
if(TARGET fbsched_transport_fastdds)
  list(APPEND _fbsched_dev_depends "libfastrtps-dev" "libfastcdr-dev")
endif()
if(TARGET fbsched_transport_cyclonedds)
  list(APPEND _fbsched_dev_depends "cyclonedds-dev")
endif()
list(JOIN _fbsched_dev_depends ", " CPACK_DEBIAN_DEVEL_PACKAGE_DEPENDS)

# Every install component: devel goes to fbsched-dev, everything else to fbsched.
get_cmake_property(_fbsched_components COMPONENTS)
set(CPACK_COMPONENTS_ALL ${_fbsched_components})
# include(CPack) writes CPackConfig.cmake from the variables above; the component
# commands below append to it.
include(CPack)
cpack_add_component_group(runtime DISPLAY_NAME "fbsched"
  DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION_SUMMARY}")
cpack_add_component_group(devel DISPLAY_NAME "fbsched-dev"
  DESCRIPTION "fbsched headers, static libraries, CMake package and pkg-config file")
foreach(c IN LISTS _fbsched_components)
  if(c STREQUAL "devel")
    cpack_add_component(${c} GROUP devel)
  else()
    cpack_add_component(${c} GROUP runtime)
  endif()
endforeach()
