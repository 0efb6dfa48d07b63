// SPDX-License-Identifier: Apache-2.0
// Every topic type, filled to every bound with values the table generates,
// written by one vendor and read by the other within this process: both
// converters map every field, and agree on the wire (both vendors' generated
// code comes from one IDL, so a byte-level change would break a cross pair).
// FBSCHED_TEST_WRITER, FBSCHED_TEST_READER and FBSCHED_TEST_DOMAIN pick the
// pair and the domain.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fbsched/msg/reflect.hpp>
#include <fbsched/transport/transport.hpp>
#include <string>
#include <type_traits>
#include <vector>

namespace {

namespace msg = fbsched::msg;
namespace tr = fbsched::transport;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : fallback;
}

// Distinct, non-default values everywhere, so that a field a converter drops
// or swaps shows.
class Filler {
 public:
  template <msg::Reflected T>
  void fill(T& sample) {
    msg::for_each_field(sample, [&](const msg::FieldInfo& info, auto& m) { value(info.bound, m); });
  }

 private:
  template <class M>
  void value(std::size_t bound, M& m) {
    ++n_;
    if constexpr (std::is_same_v<M, std::string>) {
      m.clear();
      for (std::size_t i = 0; i < bound; ++i) m += static_cast<char>('a' + (n_ + i) % 26);
    } else if constexpr (msg::is_sequence_v<M>) {
      m.resize(bound);
      for (auto& e : m) {
        if constexpr (msg::Reflected<typename M::value_type>) {
          fill(e);
        } else {
          value(0, e);
        }
      }
    } else if constexpr (std::is_enum_v<M>) {
      m = static_cast<M>(msg::ReflectEnum<M>::enumerators.size() - 1);
    } else if constexpr (std::is_floating_point_v<M>) {
      m = static_cast<M>(n_) + 0.25;
    } else if constexpr (std::is_signed_v<M>) {
      m = -static_cast<M>(n_) * 1'000'000'007;
    } else {
      m = static_cast<M>(n_ * 2'654'435'761u);
    }
  }

  std::uint64_t n_ = 0;
};

class RoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = static_cast<std::uint32_t>(std::stoul(env_or("FBSCHED_TEST_DOMAIN", "69")));
    writer_ = make(env_or("FBSCHED_TEST_WRITER", std::string(tr::default_vendor())), "writer");
    reader_ = make(env_or("FBSCHED_TEST_READER", std::string(tr::default_vendor())), "reader");
  }

  std::unique_ptr<tr::Participant> make(const std::string& vendor, const std::string& role) const {
    tr::ParticipantOptions o;
    o.vendor = vendor;
    o.domain_id = domain_;
    o.name = "fbsched-roundtrip-" + role;
    return std::make_unique<tr::Participant>(o);
  }

  template <class T>
  void round_trip() {
    const std::string name(msg::Reflect<T>::name);
    const std::string topic = "fbsched/test/roundtrip/" + name + "/" + std::to_string(getpid());
    tr::QosProfile q;
    q.history = tr::History::keep_all;
    auto reader = reader_->create_reader<T>(topic, q);
    auto writer = writer_->create_writer<T>(topic, q);
    ASSERT_TRUE(writer.wait_for_matched(1, 10s)) << name;
    ASSERT_TRUE(reader.wait_for_matched(1, 10s)) << name;

    T sent{};
    Filler{}.fill(sent);
    // Matched is not yet delivered: a Cyclone reader can take a Fast
    // writer's first sample for history it need not deliver to a volatile
    // reader. So the same sample goes again until one arrives.
    std::vector<tr::Sample<T>> got;
    const auto end = Clock::now() + 10s;
    while (got.empty() && Clock::now() < end) {
      ASSERT_TRUE(writer.write(sent).ok()) << name;
      if (reader.wait_for_data(200ms)) reader.take(got);
    }
    ASSERT_FALSE(got.empty()) << name << " did not arrive";
    for (const auto& s : got) {
      ASSERT_TRUE(s.info.valid_data) << name;
      EXPECT_TRUE(s.data == sent) << name << " changed on the way";
    }
  }

  std::uint32_t domain_ = 0;
  std::unique_ptr<tr::Participant> writer_;
  std::unique_ptr<tr::Participant> reader_;
};

TEST_F(RoundTrip, EveryTopicTypeFilledToItsBoundsArrivesUnchanged) {
  std::size_t types = 0;
  msg::for_each_struct([&]<class T>(std::type_identity<T>) {
    if constexpr (tr::Message<T>) {
      ++types;
      round_trip<T>();
    }
  });
  EXPECT_EQ(types, 13u);
}

}  // namespace
