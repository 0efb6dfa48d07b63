// SPDX-License-Identifier: Apache-2.0
// The message table against the IDL, and the bound checks derived from it.
// No DDS: the table is what both backends' converters and validate() expand,
// so checking it against idl/fbsched_msg.idl here covers all of them.

#include <gtest/gtest.h>

#include <cstdint>
#include <fbsched/msg/reflect.hpp>
#include <fbsched/transport/error.hpp>
#include <fbsched/transport/topics.hpp>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "validate.hpp"

namespace {

namespace msg = fbsched::msg;
namespace tr = fbsched::transport;

// ---- the IDL, as far as fbsched's file uses it ----

struct IdlField {
  bool key = false;
  std::string type;  // normalised: no spaces, constants replaced by values
  std::string name;
};

struct Idl {
  std::map<std::string, std::size_t> constants;
  std::map<std::string, std::vector<std::string>> enums;
  std::map<std::string, std::vector<IdlField>> structs;
  std::vector<std::string> struct_order;
};

std::string without_comments(const std::string& text) {
  return std::regex_replace(std::regex_replace(text, std::regex(R"(//[^\n]*)"), ""),
                            std::regex(R"(/\*[\s\S]*?\*/)"), "");
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\n");
  const auto e = s.find_last_not_of(" \t\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// "sequence<double, MAX_STATE>" -> "sequence<double,8>"
std::string normalise_type(std::string type, const std::map<std::string, std::size_t>& constants) {
  type = std::regex_replace(type, std::regex(R"(\s*([<>,])\s*)"), "$1");
  type = std::regex_replace(type, std::regex(R"(\s+)"), " ");
  for (const auto& [name, value] : constants) {
    type = std::regex_replace(type, std::regex("\\b" + name + "\\b"), std::to_string(value));
  }
  return type;
}

Idl parse_idl(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = without_comments(ss.str());
  Idl idl;
  const std::regex constant(R"(const\s+unsigned\s+long\s+(\w+)\s*=\s*(\d+)\s*;)");
  for (std::sregex_iterator i(text.begin(), text.end(), constant), e; i != e; ++i) {
    idl.constants[(*i)[1]] = std::stoul((*i)[2]);
  }
  const std::regex enumeration(R"(enum\s+(\w+)\s*\{([^}]*)\})");
  for (std::sregex_iterator i(text.begin(), text.end(), enumeration), e; i != e; ++i) {
    std::stringstream body((*i)[2].str());
    for (std::string item; std::getline(body, item, ',');) {
      if (!trim(item).empty()) idl.enums[(*i)[1]].push_back(trim(item));
    }
  }
  const std::regex structure(R"(struct\s+(\w+)\s*\{([^}]*)\})");
  const std::regex member(R"(^(@key\s+)?(.*\S)\s+(\w+)$)");
  for (std::sregex_iterator i(text.begin(), text.end(), structure), e; i != e; ++i) {
    const std::string name = (*i)[1];
    idl.struct_order.push_back(name);
    std::stringstream body((*i)[2].str());
    for (std::string item; std::getline(body, item, ';');) {
      item = trim(item);
      if (item.empty()) continue;
      std::smatch m;
      if (!std::regex_match(item, m, member)) {
        ADD_FAILURE() << "cannot parse member '" << item << "' of " << name;
        continue;
      }
      idl.structs[name].push_back({m[1].matched, normalise_type(m[2], idl.constants), m[3]});
    }
  }
  return idl;
}

const Idl& idl() {
  static const Idl parsed = parse_idl(FBSCHED_IDL_FILE);
  return parsed;
}

// ---- the table, spelled as IDL ----

template <class T>
std::string idl_type(std::size_t bound) {
  if constexpr (std::is_same_v<T, std::uint32_t>)
    return "unsigned long";
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return "unsigned long long";
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return "long";
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return "long long";
  else if constexpr (std::is_same_v<T, double>)
    return "double";
  else if constexpr (std::is_same_v<T, std::string>)
    return "string<" + std::to_string(bound) + ">";
  else if constexpr (std::is_enum_v<T>)
    return std::string(msg::ReflectEnum<T>::name);
  else if constexpr (msg::Reflected<T>)
    return std::string(msg::Reflect<T>::name);
  else if constexpr (msg::is_sequence_v<T>) {
    return "sequence<" + idl_type<typename T::value_type>(0) + "," + std::to_string(bound) + ">";
  } else
    static_assert(!sizeof(T), "a C++ type the test cannot spell in IDL");
}

template <class T>
std::vector<IdlField> table_fields() {
  std::vector<IdlField> out;
  const T probe{};
  msg::for_each_field(probe, [&]<class M>(const msg::FieldInfo& info, const M&) {
    out.push_back({info.key, idl_type<M>(info.bound), std::string(info.name)});
  });
  return out;
}

TEST(MessageTable, ConstantsAreTheIdlConstants) {
  std::map<std::string, std::size_t> table;
  for (const auto& c : msg::constants) table[std::string(c.idl_name)] = c.value;
  EXPECT_EQ(table, idl().constants);
}

TEST(MessageTable, EnumsHaveTheIdlEnumeratorsInOrder) {
  std::size_t count = 0;
  msg::for_each_enum([&]<class E>(std::type_identity<E>) {
    ++count;
    const std::string name(msg::ReflectEnum<E>::name);
    ASSERT_TRUE(idl().enums.contains(name)) << name << " is not in the IDL";
    const auto& idl_names = idl().enums.at(name);
    const auto& ours = msg::ReflectEnum<E>::enumerators;
    ASSERT_EQ(idl_names.size(), ours.size()) << name;
    for (std::size_t i = 0; i < ours.size(); ++i) {
      // KIND_OTHER <-> other, TIME_RUN_START <-> run_start.
      std::string lower;
      for (char ch : idl_names[i])
        lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      EXPECT_TRUE(lower.ends_with("_" + std::string(ours[i])))
          << name << ": " << idl_names[i] << " vs " << ours[i];
    }
  });
  EXPECT_EQ(count, idl().enums.size());
}

TEST(MessageTable, StructsHaveTheIdlFieldsInOrder) {
  std::vector<std::string> order;
  msg::for_each_struct([&]<class T>(std::type_identity<T>) {
    const std::string name(msg::Reflect<T>::name);
    order.push_back(name);
    ASSERT_TRUE(idl().structs.contains(name)) << name << " is not in the IDL";
    const auto& want = idl().structs.at(name);
    const auto got = table_fields<T>();
    ASSERT_EQ(got.size(), want.size()) << name << ": field count";
    EXPECT_EQ(msg::Reflect<T>::field_count, want.size()) << name;
    for (std::size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(got[i].name, want[i].name) << name << " field " << i;
      EXPECT_EQ(got[i].type, want[i].type) << name << "." << want[i].name;
      EXPECT_EQ(got[i].key, want[i].key) << name << "." << want[i].name << ": @key";
    }
  });
  // Nested before use in both, so the same order is no constraint.
  EXPECT_EQ(order, idl().struct_order);
}

// ---- validate(), case by case from the table ----

// One way to change a default sample of T, and what validate() must say.
template <class T>
struct Case {
  std::string what;              // for the failure message
  std::function<void(T&)> edit;  // applied to a default T
  tr::Errc expected;             // Errc::ok: accepted
  std::string path;              // the field the error names
};

template <class T>
std::vector<Case<T>> cases_for(const std::string& prefix);

// The cases of one field, reached through `get` from a T.
template <class T, class M>
void field_cases(std::vector<Case<T>>& out, const std::string& path, std::size_t bound,
                 std::function<M&(T&)> get) {
  const auto add = [&](std::string what, std::function<void(M&)> edit, tr::Errc e) {
    out.push_back({path + " " + what, [get, edit](T& s) { edit(get(s)); }, e, path});
  };
  if constexpr (std::is_same_v<M, std::string>) {
    add(
        "at its bound", [bound](M& m) { m.assign(bound, 'x'); }, tr::Errc::ok);
    add(
        "over its bound", [bound](M& m) { m.assign(bound + 1, 'x'); }, tr::Errc::bound_exceeded);
    add(
        "with a NUL", [](M& m) { m = std::string("a\0b", 3); }, tr::Errc::bad_parameter);
  } else if constexpr (msg::is_sequence_v<M>) {
    add(
        "at its bound", [bound](M& m) { m.resize(bound); }, tr::Errc::ok);
    add(
        "over its bound", [bound](M& m) { m.resize(bound + 1); }, tr::Errc::bound_exceeded);
    if constexpr (msg::is_struct_sequence_v<M>) {
      using E = typename M::value_type;
      for (auto& c : cases_for<E>(path + "[]")) {
        // The element's violation must be found in any position, here the last.
        out.push_back({c.what + " (element " + std::to_string(bound - 1) + ")",
                       [get, bound, edit = c.edit](T& s) {
                         auto& v = get(s);
                         v.resize(bound);
                         edit(v.back());
                       },
                       c.expected, c.path});
      }
    }
  } else if constexpr (std::is_enum_v<M>) {
    const auto n = static_cast<std::uint32_t>(msg::ReflectEnum<M>::enumerators.size());
    add(
        "at its last enumerator", [n](M& m) { m = static_cast<M>(n - 1); }, tr::Errc::ok);
    add(
        "past its last enumerator", [n](M& m) { m = static_cast<M>(n); }, tr::Errc::bad_parameter);
  }
}

template <class T>
std::vector<Case<T>> cases_for(const std::string& prefix) {
  std::vector<Case<T>> out;
  std::size_t index = 0;
  const T probe{};
  msg::for_each_field(probe, [&]<class M>(const msg::FieldInfo& info, const M&) {
    // Reach the field again by position: the table's order is for_each_field's.
    const std::size_t mine = index++;
    std::function<M&(T&)> get = [mine](T& s) -> M& {
      M* found = nullptr;
      std::size_t i = 0;
      msg::for_each_field(s, [&]<class N>(const msg::FieldInfo&, N& m) {
        if constexpr (std::is_same_v<N, M>) {
          if (i == mine) found = &m;
        }
        ++i;
      });
      return *found;
    };
    field_cases<T, M>(out, prefix + "." + std::string(info.name), info.bound, get);
  });
  return out;
}

TEST(Validate, EveryBoundOfEveryMessageIsEnforced) {
  std::size_t checked = 0;
  std::size_t rejected = 0;
  msg::for_each_struct([&]<class T>(std::type_identity<T>) {
    if constexpr (tr::Message<T>) {
      const auto type = tr::TopicType<T>::type_id;
      const T plain{};
      EXPECT_TRUE(tr::detail::validate(type, &plain).ok()) << msg::Reflect<T>::name << " default";
      for (const auto& c : cases_for<T>(std::string(msg::Reflect<T>::name))) {
        T sample{};
        c.edit(sample);
        const auto status = tr::detail::validate(type, &sample);
        ++checked;
        if (c.expected == tr::Errc::ok) {
          EXPECT_TRUE(status.ok()) << c.what << ": " << status.message();
          continue;
        }
        ++rejected;
        EXPECT_EQ(status.code(), c.expected) << c.what << ": " << status.message();
        EXPECT_EQ(status.message().rfind(c.path + " ", 0), 0u)
            << c.what << ": " << status.message();
      }
    }
  });
  // Every string, sequence and enum of the 13 topic types, nested ones included.
  EXPECT_GE(checked, 49u);
  EXPECT_GE(rejected, 28u);
}

TEST(Validate, KeepsTheMessagesPeersAndLogsRelyOn) {
  msg::PeriodCommand c;
  c.periods.resize(msg::kMaxTasks + 1);
  EXPECT_EQ(tr::detail::validate(tr::TypeId::period_command, &c).message(),
            "PeriodCommand.periods has 17 elements, IDL bound is 16");
  c.periods.clear();
  c.policy.assign(msg::kMaxName + 1, 'p');
  EXPECT_EQ(tr::detail::validate(tr::TypeId::period_command, &c).message(),
            "PeriodCommand.policy is 33 bytes, IDL bound is 32");
  msg::JobStatistics s;
  s.tasks.resize(2);
  s.tasks[1].name.assign(msg::kMaxName + 1, 'n');
  EXPECT_EQ(tr::detail::validate(tr::TypeId::job_statistics, &s).message(),
            "JobStatistics.tasks[].name is 33 bytes, IDL bound is 32");
  msg::ComponentStatus st;
  st.state = static_cast<msg::ComponentState>(7);
  EXPECT_EQ(tr::detail::validate(tr::TypeId::component_status, &st).message(),
            "ComponentStatus.state has value 7 outside the enum");
}

}  // namespace
