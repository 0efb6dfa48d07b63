# SPDX-License-Identifier: Apache-2.0
# Copies IN to OUT with the outer IDL module renamed to fbsched_fastdds.
# Why: Fast DDS generates C++ classes named after the IDL scope, which would
# collide with fbsched's own fbsched::msg structs in the backend. The backend
# registers the types under their real names (fbsched::msg::X), so the wire
# and other vendors never see the rename.
file(READ "${IN}" text)
string(REGEX REPLACE "(^|\n)module fbsched {" "\\1module fbsched_fastdds {" text "${text}")
file(WRITE "${OUT}.tmp" "${text}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
