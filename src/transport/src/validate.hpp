// SPDX-License-Identifier: Apache-2.0
#pragma once
// IDL bound checks on domain structs, shared by every backend: a write over a
// bound fails before anything is sent, and a received sample over a bound
// (possible with Fast DDS, whose generated sequences are unbounded vectors)
// is dropped.

#include <fbsched/transport/error.hpp>
#include <fbsched/transport/topics.hpp>

namespace fbsched::transport::detail {

/// `sample` points to the domain struct of `type`.
Status validate(TypeId type, const void* sample);

}  // namespace fbsched::transport::detail
