// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: decoding every wire type from raw CDR bytes with Cyclone DDS
// 0.10, along the path its default serdata takes on receipt
// (serdata_default_from_ser_iov_common and serdata_default_to_sample in
// ddsi_serdata_default.c): the encapsulation header, dds_stream_normalize(),
// which validates untrusted CDR against the idlc-generated ops (bounds, string
// terminators, sequence lengths, byte swapping), key extraction, then
// dds_stream_read_sample(); then fbsched's conversion to the domain struct and
// the IDL bound checks. Input format: wire_types.hpp.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata_default.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "cyclonedds/convert.hpp"  // src/transport
#include "wire_types.hpp"

namespace {

// The sertype Cyclone builds for a topic (ddsi_sertype_default_init), reduced to
// what normalising, key extraction and reading use: no domain is needed.
struct Sertype {
  ddsi_sertype_default st{};
  std::vector<ddsi_sertype_default_desc_key_t> keys;

  explicit Sertype(const dds_topic_descriptor_t* desc) {
    st.encoding_format = CDR_ENC_FORMAT_PLAIN;  // every type is @final
    st.type.size = desc->m_size;
    st.type.align = desc->m_align;
    st.type.flagset = desc->m_flagset;
    for (std::uint32_t i = 0; i < desc->m_nkeys; ++i)
      keys.push_back({desc->m_keys[i].m_offset, desc->m_keys[i].m_idx});
    st.type.keys.nkeys = desc->m_nkeys;
    st.type.keys.keys = keys.data();
    st.type.ops.nops = dds_stream_countops(desc->m_ops, desc->m_nkeys, desc->m_keys);
    st.type.ops.ops = const_cast<std::uint32_t*>(desc->m_ops);
    st.opt_size_xcdr1 = dds_stream_check_optimize(&st.type, CDR_ENC_VERSION_1);
    st.opt_size_xcdr2 = dds_stream_check_optimize(&st.type, CDR_ENC_VERSION_2);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5) return 0;  // type byte + CDR header
  const auto id = fbsched::fuzz::type_of(data[0]);
  const auto& ops = fbsched::transport::cyclonedds::type_ops(id);
  static std::vector<std::unique_ptr<Sertype>> types(fbsched::transport::detail::kTypeCount);
  auto& type = types[static_cast<std::size_t>(id)];
  if (!type) type = std::make_unique<Sertype>(ops.descriptor);

  // The header: identifier (big-endian on the wire) and options.
  const unsigned identifier = (unsigned{data[1]} << 8) | data[2];
  bool big_endian = false;
  std::uint32_t xcdr = 0;
  switch (identifier) {
    case 0x0000:
      big_endian = true;
      xcdr = CDR_ENC_VERSION_1;
      break;  // CDR_BE
    case 0x0001:
      xcdr = CDR_ENC_VERSION_1;
      break;  // CDR_LE
    // XCDR2 (0x0006, 0x0007) is not fuzzed: Cyclone 0.10.2's normalizer checks only 4
    // bytes for an 8-byte value in XCDR2 (check_align_prim, fixed upstream in 11.0.0 by
    // 9dd9e7527 "Fix in cdrstream check_align for XCDR2"), so a truncated XCDR2 sample is
    // read up to 4 bytes past its end. Found by this target; docs/reliability.md.
    default:
      return 0;  // other encodings (PL, delimited) are refused for a @final type
  }
  const std::uint32_t pad = data[4] & 2u;
  const std::uint32_t body = static_cast<std::uint32_t>(size - 5);
  if (body < pad) return 0;
  // Cyclone copies the payload into an 8-byte aligned serdata before normalising in place.
  std::vector<std::uint64_t> buf(std::max<std::size_t>(1, (body + 7) / 8));  // never null
  std::memcpy(buf.data(), data + 5, body);
  const bool bswap = big_endian != (DDSRT_ENDIAN == DDSRT_BIG_ENDIAN);
  std::uint32_t actual = 0;
  if (!dds_stream_normalize(buf.data(), body - pad, bswap, xcdr, &type->st, false, &actual))
    return 0;
  if (actual > body - pad) std::abort();  // normalize promises *actual_size <= size

  dds_istream_t is;
  dds_istream_init(&is, actual, buf.data(), xcdr);
  dds_ostream_t os;
  dds_ostream_init(&os, 0, xcdr);
  const bool key_ok = dds_stream_extract_key_from_data(&is, &os, &type->st);
  dds_ostream_fini(&os);
  if (!key_ok) return 0;

  void* wire = std::calloc(1, ops.descriptor->m_size);
  dds_istream_init(&is, actual, buf.data(), xcdr);
  dds_stream_read_sample(&is, wire, &type->st);
  fbsched::fuzz::with_type(id, [&]<class T>(std::type_identity<T>) {
    T sample{};
    ops.from_wire(wire, &sample);
    fbsched::fuzz::check_decoded(sample);
  });
  dds_stream_free_sample(wire, ops.descriptor->m_ops);
  std::free(wire);
  return 0;
}
