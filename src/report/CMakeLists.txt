# SPDX-License-Identifier: Apache-2.0
# fbsched::report: the run's output files (docs/outputs.md), checked writes,
# the one CSV writer, and the results tables.
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the scenario file
add_library(fbsched_report src/file.cpp src/csv.cpp src/table.cpp src/outputs.cpp src/trace_files.cpp
  src/summary_read.cpp)
add_library(fbsched::report ALIAS fbsched_report)
target_include_directories(fbsched_report PUBLIC include)
# nlohmann-json is header-only and private: no installed header includes it.
target_link_libraries(fbsched_report PUBLIC fbsched::sim
  PRIVATE fbsched::yaml fbsched::version OpenSSL::Crypto
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> fbsched::warnings)
