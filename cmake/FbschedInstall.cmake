# SPDX-License-Identifier: Apache-2.0
# Install rules and the CMake package: `cmake --install <build>` puts the
# libraries (static), public headers, executables, data, deployments and docs
# under the prefix, and exports the libraries as fbsched::<name>, so that
# `find_package(fbsched CONFIG REQUIRED)` works from there. Also fbsched.pc.
#
# Included once at the end of the top-level CMakeLists.txt, after every target
# exists, so that the libraries' own CMakeLists stay as they are: this file
# gives each exported target its export name and install include directory.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(FBSCHED_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/fbsched")
# Where sched::data_dir() looks next to an installed program: <bin>/../share/fbsched/data.
set(FBSCHED_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/fbsched")

# The public libraries, dependencies first, with the source folder whose include/
# holds their public headers (- for none). The vendor backends and the generated IDL
# libraries are installed as compiled archives only: the static transport links them.
set(_fbsched_libs
  fbsched_version    -
  fbsched_core       core
  fbsched_kernel     kernel
  fbsched_sched      sched
  fbsched_plugin_api plugin
  fbsched_plugin     -
  fbsched_yaml       config
  fbsched_config     config
  fbsched_sim        sim
  fbsched_report     report
  fbsched_fuzzy      fuzzy
  fbsched_policies   -
  fbsched_launch     launch
  fbsched_msg        transport
  fbsched_transport_core -
  fbsched_idl_fastdds    -
  fbsched_transport_fastdds -
  fbsched_idl_cyclonedds -
  fbsched_transport_cyclonedds -
  fbsched_transport  -
  fbsched_wire       wire
  fbsched_node       node
  fbsched_nodes      nodes)

# Wraps each directory in $<BUILD_INTERFACE:...> (source and build paths mean
# nothing in an install) and adds the installed include directory.
function(_fbsched_install_includes target property)
  get_target_property(dirs ${target} ${property})
  if(NOT dirs)
    return()
  endif()
  set(out "")
  foreach(d IN LISTS dirs)
    if(d MATCHES "^\\$<")
      list(APPEND out "${d}")
    else()
      list(APPEND out "$<BUILD_INTERFACE:${d}>")
    endif()
  endforeach()
  set_target_properties(${target} PROPERTIES ${property} "${out}")
endfunction()

# Link-only dependencies that mean nothing to a consumer stay in the build tree:
# the warning flags, and cyclone's idlc source target (compiled into the IDL library).
function(_fbsched_hide_build_only target)
  get_target_property(libs ${target} INTERFACE_LINK_LIBRARIES)
  if(NOT libs)
    return()
  endif()
  set(out "")
  foreach(l IN LISTS libs)
    if(l MATCHES "warnings>?$" OR l MATCHES "_idlc>?$")
      list(APPEND out "$<BUILD_INTERFACE:${l}>")
    else()
      list(APPEND out "${l}")
    endif()
  endforeach()
  set_target_properties(${target} PROPERTIES INTERFACE_LINK_LIBRARIES "${out}")
endfunction()

set(_fbsched_export_targets "")
set(_fbsched_pc_libs "")
list(LENGTH _fbsched_libs _n)
math(EXPR _last "${_n} - 1")
foreach(i RANGE 0 ${_last} 2)
  math(EXPR j "${i} + 1")
  list(GET _fbsched_libs ${i} target)
  list(GET _fbsched_libs ${j} dir)
  if(NOT TARGET ${target})
    continue()
  endif()
  string(REGEX REPLACE "^fbsched_" "" export_name "${target}")
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  _fbsched_install_includes(${target} INTERFACE_INCLUDE_DIRECTORIES)
  _fbsched_install_includes(${target} INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  _fbsched_hide_build_only(${target})
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    list(PREPEND _fbsched_pc_libs "-l${target}")
  endif()
  if(NOT dir STREQUAL "-")
    target_include_directories(${target} INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    install(DIRECTORY "${PROJECT_SOURCE_DIR}/src/${dir}/include/"
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT devel)
  endif()
  list(APPEND _fbsched_export_targets ${target})
endforeach()
target_include_directories(fbsched_version INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(FILES "${FBSCHED_VERSION_INCLUDE_DIR}/fbsched/version.hpp"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fbsched COMPONENT devel)

install(TARGETS ${_fbsched_export_targets} EXPORT fbschedTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT devel
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The programs: all in bin/, so the launcher finds the components next to itself
# and sched::data_dir() finds <bin>/../share/fbsched/data.
set(_fbsched_programs fbsched fbsched-launch fbsched-plant fbsched-executor
    fbsched-scheduler fbsched-logger fbsched-fuzzy-table fbsched-watch)
foreach(p IN LISTS _fbsched_programs)
  if(TARGET ${p})
    install(TARGETS ${p} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
  endif()
endforeach()

# Data: fuzzy designs and Table 2; deployments, scenarios, QoS and DDS profiles; docs.
install(DIRECTORY "${PROJECT_SOURCE_DIR}/data/" DESTINATION ${FBSCHED_INSTALL_DATADIR}/data
        COMPONENT runtime)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/deploy/" DESTINATION ${FBSCHED_INSTALL_DATADIR}/deploy
        COMPONENT runtime)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/" DESTINATION ${CMAKE_INSTALL_DOCDIR}
        COMPONENT runtime)
# The plotting scripts (Debian's /usr/bin/python3 with numpy and matplotlib).
install(PROGRAMS "${PROJECT_SOURCE_DIR}/tools/plot.py" "${PROJECT_SOURCE_DIR}/tools/plot_fuzzy.py"
        DESTINATION ${FBSCHED_INSTALL_DATADIR}/tools COMPONENT runtime)
foreach(f README.md LICENSE CHANGELOG.md)
  if(EXISTS "${PROJECT_SOURCE_DIR}/${f}")
    install(FILES "${PROJECT_SOURCE_DIR}/${f}" DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
  endif()
endforeach()

# The CMake package.
install(EXPORT fbschedTargets NAMESPACE fbsched:: DESTINATION ${FBSCHED_INSTALL_CMAKEDIR}
        COMPONENT devel)
set(FBSCHED_DATA_INSTALL_DIR "${FBSCHED_INSTALL_DATADIR}/data")
set(FBSCHED_DEPLOY_INSTALL_DIR "${FBSCHED_INSTALL_DATADIR}/deploy")
configure_package_config_file(
  "${CMAKE_CURRENT_LIST_DIR}/fbschedConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/fbschedConfig.cmake"
  INSTALL_DESTINATION ${FBSCHED_INSTALL_CMAKEDIR}
  PATH_VARS FBSCHED_DATA_INSTALL_DIR FBSCHED_DEPLOY_INSTALL_DIR CMAKE_INSTALL_BINDIR)
# 0.x: a minor version may break the API, so 0.2 accepts 0.2.* only.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/fbschedConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/fbschedConfig.cmake"
              "${PROJECT_BINARY_DIR}/fbschedConfigVersion.cmake"
        DESTINATION ${FBSCHED_INSTALL_CMAKEDIR} COMPONENT devel)

# pkg-config: every fbsched archive, dependents first, then the vendors' libraries.
set(_pc_private "")
if(TARGET fbsched_transport_fastdds)
  string(APPEND _pc_private " -L$<TARGET_LINKER_FILE_DIR:fastrtps> -lfastrtps"
                            " -L$<TARGET_LINKER_FILE_DIR:fastcdr> -lfastcdr")
endif()
if(TARGET fbsched_transport_cyclonedds)
  string(APPEND _pc_private " -L$<TARGET_LINKER_FILE_DIR:CycloneDDS::ddsc> -lddsc")
endif()
list(JOIN _fbsched_pc_libs " " FBSCHED_PC_LIBS)
set(FBSCHED_PC_LIBS_PRIVATE "${_pc_private}")
# ${pcfiledir} is <prefix>/<libdir>/pkgconfig, however deep the libdir is.
file(RELATIVE_PATH FBSCHED_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
string(REGEX REPLACE "/$" "" FBSCHED_PC_TO_PREFIX "${FBSCHED_PC_TO_PREFIX}")
configure_file("${CMAKE_CURRENT_LIST_DIR}/fbsched.pc.in" "${PROJECT_BINARY_DIR}/fbsched.pc.gen" @ONLY)
file(GENERATE OUTPUT "${PROJECT_BINARY_DIR}/fbsched.pc" INPUT "${PROJECT_BINARY_DIR}/fbsched.pc.gen")
install(FILES "${PROJECT_BINARY_DIR}/fbsched.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT devel)
