// SPDX-License-Identifier: Apache-2.0
// Writes the CDR seed corpus (tests/fuzz/corpus/cdr/): one sample of every wire
// type, its sequences and strings non-empty, serialized by Fast DDS's generated
// type support (XCDR1, little-endian, as both vendors send it here), in the
// input format of wire_types.hpp. Usage: fbsched_fuzz_cdr_seeds DIR
#include <cstdio>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fstream>
#include <memory>
#include <string>

#include "fastdds/convert.hpp"
#include "wire_types.hpp"

namespace {

// Fills every field with something non-default: sequences get two elements.
template <class T>
void fill(T& sample);

template <class M>
void fill_member(M& m, int i) {
  if constexpr (std::is_same_v<M, std::string>) {
    m = "seed" + std::to_string(i);
  } else if constexpr (fbsched::msg::is_sequence_v<M>) {
    m.resize(2);
    for (auto& e : m) fill_member(e, i);
  } else if constexpr (std::is_enum_v<M>) {
    m = static_cast<M>(1);
  } else if constexpr (std::is_arithmetic_v<M>) {
    m = static_cast<M>(i + 1);
  } else {
    fill(m);
  }
}

template <class T>
void fill(T& sample) {
  int i = 0;
  fbsched::msg::for_each_field(
      sample, [&](const fbsched::msg::FieldInfo&, auto& member) { fill_member(member, i++); });
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  for (std::size_t t = 0; t < fbsched::transport::detail::kTypeCount; ++t) {
    const auto id = static_cast<fbsched::transport::TypeId>(t);
    const auto& ops = fbsched::transport::fastdds::type_ops(id);
    std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(ops.make_type());
    fbsched::fuzz::with_type(id, [&]<class T>(std::type_identity<T>) {
      T sample{};
      fill(sample);
      void* wire = type->createData();
      ops.to_wire(&sample, wire);
      eprosima::fastrtps::rtps::SerializedPayload_t payload(type->m_typeSize);
      if (!type->serialize(wire, &payload)) std::abort();
      type->deleteData(wire);
      std::ofstream out(std::string(argv[1]) + "/" + std::to_string(t) + ".bin", std::ios::binary);
      out.put(static_cast<char>(t));
      out.write(reinterpret_cast<const char*>(payload.data), payload.length);
    });
  }
  return 0;
}
