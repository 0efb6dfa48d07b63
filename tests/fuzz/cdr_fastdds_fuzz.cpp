// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: decoding every wire type from raw CDR bytes with Fast DDS,
// as a Fast DDS reader does on receipt: the fastddsgen-generated type support's
// deserialize() (eprosima::fastcdr), then fbsched's conversion to the domain
// struct and the IDL bound checks. Input format: wire_types.hpp.
#include <cstring>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <memory>

#include "fastdds/convert.hpp"  // src/transport
#include "wire_types.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto id = fbsched::fuzz::type_of(data[0]);
  const auto& ops = fbsched::transport::fastdds::type_ops(id);
  static std::unique_ptr<eprosima::fastdds::dds::TopicDataType>
      types[fbsched::transport::detail::kTypeCount];
  auto& type = types[static_cast<std::size_t>(id)];
  if (!type) type.reset(ops.make_type());

  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size - 1));
  if (size > 1) std::memcpy(payload.data, data + 1, size - 1);
  payload.length = static_cast<std::uint32_t>(size - 1);
  void* wire = type->createData();
  // The generated deserialize() returns false for a short buffer; anything it
  // throws would escape into Fast DDS's receive thread, so it is a finding.
  if (type->deserialize(&payload, wire)) {
    fbsched::fuzz::with_type(id, [&]<class T>(std::type_identity<T>) {
      T sample{};
      ops.from_wire(wire, &sample);
      fbsched::fuzz::check_decoded(sample);
    });
  }
  type->deleteData(wire);
  return 0;
}
