# SPDX-License-Identifier: Apache-2.0
# fbsched::security: `fbsched security init` (docs/security.md). Writes a CA, an
# identity per component, and the signed DDS Security governance and permissions
# documents, with OpenSSL's libcrypto. No DDS here: the transport backends read
# the files it writes (src/transport/src/security.cpp).
find_package(OpenSSL 1.1 REQUIRED COMPONENTS Crypto)
add_library(fbsched_security src/policy.cpp src/pki.cpp)
add_library(fbsched::security ALIAS fbsched_security)
target_include_directories(fbsched_security PUBLIC include)
target_compile_features(fbsched_security PUBLIC cxx_std_20)
target_link_libraries(fbsched_security PRIVATE fbsched::msg OpenSSL::Crypto fbsched::warnings)
