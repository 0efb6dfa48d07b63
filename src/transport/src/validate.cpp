// SPDX-License-Identifier: Apache-2.0
#include "validate.hpp"

#include <array>
#include <fbsched/msg/reflect.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "message_types.hpp"

namespace fbsched::transport::detail {
namespace {

// Where a field sits, e.g. JobStatistics.tasks[].name. Kept as a chain of
// views and spelled out only on failure, so that a sample within its bounds
// costs no allocation.
struct Path {
  const Path* parent;
  std::string_view name;
  std::string_view separator;  // between the parent and this name

  std::string text() const {
    return parent == nullptr ? std::string(name)
                             : parent->text() + std::string(separator) + std::string(name);
  }
};

// Walks a sample with the table and keeps the first violation.
class Checker {
 public:
  template <msg::Reflected T>
  void check_struct(const Path& at, const T& sample) {
    msg::for_each_field(sample, [&](const msg::FieldInfo& info, const auto& member) {
      if (status_.ok()) check_field(Path{&at, info.name, "."}, info, member);
    });
  }

  Status done() { return std::move(status_); }

 private:
  template <class M>
  void check_field(const Path& at, const msg::FieldInfo& info, const M& m) {
    if constexpr (std::is_same_v<M, std::string>) {
      if (m.size() > info.bound) {
        fail(Errc::bound_exceeded, at,
             "is " + std::to_string(m.size()) + " bytes, IDL bound is " +
                 std::to_string(info.bound));
      } else if (m.find('\0') != std::string::npos) {
        fail(Errc::bad_parameter, at, "contains a NUL byte, which IDL strings cannot carry");
      }
    } else if constexpr (msg::is_sequence_v<M>) {
      if (m.size() > info.bound) {
        fail(Errc::bound_exceeded, at,
             "has " + std::to_string(m.size()) + " elements, IDL bound is " +
                 std::to_string(info.bound));
      } else if constexpr (msg::is_struct_sequence_v<M>) {
        const Path element{&at, "[]", ""};
        for (const auto& e : m) {
          if (!status_.ok()) break;
          check_struct(element, e);
        }
      }
    } else if constexpr (std::is_enum_v<M>) {
      const auto value = static_cast<std::underlying_type_t<M>>(m);
      if (value >= msg::ReflectEnum<M>::enumerators.size()) {
        fail(Errc::bad_parameter, at, "has value " + std::to_string(value) + " outside the enum");
      }
    } else {
      static_assert(std::is_arithmetic_v<M>,
                    "message_table.hpp: a field kind validate() does not know");
    }
  }

  void fail(Errc code, const Path& at, const std::string& what) {
    status_ = Status(code, at.text() + " " + what);
  }

  Status status_;
};

using Check = Status (*)(const void*);

struct MakeCheck {
  template <class T>
  Check operator()() const {
    return [](const void* sample) {
      Checker c;
      c.check_struct(Path{nullptr, msg::Reflect<T>::name, ""}, *static_cast<const T*>(sample));
      return c.done();
    };
  }
};

}  // namespace

Status validate(TypeId type, const void* sample) {
  if (static_cast<std::size_t>(type) >= kTypeCount) return {Errc::bad_parameter, "unknown type id"};
  return table_entry<Check, MakeCheck>(type)(sample);
}

}  // namespace fbsched::transport::detail
