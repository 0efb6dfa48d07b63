// SPDX-License-Identifier: Apache-2.0
#include "fbsched/config/yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace fbsched::config {

namespace {

// A safety net under quote(): no key path or message is repeated without end.
constexpr std::size_t kMaxKeyBytes = 200;
constexpr std::size_t kMaxMessageBytes = 2000;

// Also masks control bytes: a key can hold a line break (YAML quoted keys, or a NUL that
// yaml-cpp reads as one), and a message must stay one line.
std::string cut(std::string s, std::size_t max) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  if (s.size() > max) {
    const std::size_t n = s.size();
    s.resize(max);
    s += "... (" + std::to_string(n) + " bytes)";
  }
  return s;
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, int column, std::string key,
                         std::string message)
    : ConfigError(Cut{}, std::move(file), line, column, cut(std::move(key), kMaxKeyBytes),
                  cut(std::move(message), kMaxMessageBytes)) {}

ConfigError::ConfigError(Cut, std::string file, int line, int column, std::string key,
                         std::string message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : "") +
                         (line > 0 && column > 0 ? ":" + std::to_string(column) : "") + ": " +
                         (key.empty() ? "" : key + ": ") + message),
      file_(std::move(file)),
      key_(std::move(key)),
      message_(std::move(message)),
      line_(line),
      column_(column) {}

struct Node::Impl {
  YAML::Node node;  // valid only if defined
  bool defined = false;
  std::shared_ptr<const std::string> file;
  std::string key;
  int line = 0, column = 0;
};

namespace {

std::string join(const std::string& a, std::string_view b) {
  return a.empty() ? std::string(b) : a + "." + std::string(b);
}

// A defined node's position, or the fallback (its parent's) if yaml-cpp has none.
std::pair<int, int> position(const YAML::Node& n, int line, int column) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {line, column};
  return {m.line + 1, m.column + 1};
}

std::shared_ptr<const Node::Impl> make(const YAML::Node* n,
                                       const std::shared_ptr<const std::string>& file,
                                       std::string key, int line, int column) {
  auto impl = std::make_shared<Node::Impl>();
  impl->file = file;
  impl->key = std::move(key);
  impl->line = line;
  impl->column = column;
  if (n != nullptr && n->IsDefined()) {
    impl->node = *n;
    impl->defined = true;
    std::tie(impl->line, impl->column) = position(*n, line, column);
  }
  return impl;
}

// yaml-cpp keeps both entries of a key given twice; find them, and keys that are not scalars.
class DuplicateCheck {
 public:
  explicit DuplicateCheck(std::shared_ptr<const std::string> file) : file_(std::move(file)) {}

  void walk(const YAML::Node& n, const std::string& key, int depth) {
    if (++visited_ > kMaxNodes) fail(n, key, "document too large (more than 1e6 nodes)");
    if (depth > kMaxDepth) fail(n, key, "nesting too deep");
    if (n.IsMap()) {
      std::map<std::string, int> seen;
      for (const auto& kv : n) {
        if (!kv.first.IsScalar()) fail(kv.first, key, "keys must be plain words");
        const std::string k = kv.first.Scalar();
        const std::string path = join(key, k);
        const int line = kv.first.Mark().line + 1;
        if (const auto [it, fresh] = seen.emplace(k, line); !fresh)
          fail(kv.first, path, "duplicate key (first at line " + std::to_string(it->second) + ")");
        walk(kv.second, path, depth + 1);
      }
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i)
        walk(n[i], key + "[" + std::to_string(i) + "]", depth + 1);
    }
  }

 private:
  static constexpr int kMaxDepth = 200;
  static constexpr std::size_t kMaxNodes = 1'000'000;

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& msg) {
    const auto [line, column] = position(n, 0, 0);
    throw ConfigError(*file_, line, column, key, msg);
  }

  std::shared_ptr<const std::string> file_;
  std::size_t visited_ = 0;
};

}  // namespace

Node::Node() : impl_(make(nullptr, std::make_shared<const std::string>(), "", 0, 0)) {}
Node::Node(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

const std::string& Node::key() const noexcept {
  return impl_->key;
}
const std::string& Node::file() const noexcept {
  return *impl_->file;
}
int Node::line() const noexcept {
  return impl_->line;
}
int Node::column() const noexcept {
  return impl_->column;
}

bool Node::defined() const noexcept {
  return impl_->defined;
}
bool Node::is_null() const {
  return !impl_->defined || impl_->node.IsNull();
}
bool Node::is_map() const {
  return impl_->defined && impl_->node.IsMap();
}
bool Node::is_sequence() const {
  return impl_->defined && impl_->node.IsSequence();
}
bool Node::is_scalar() const {
  return impl_->defined && impl_->node.IsScalar();
}
std::size_t Node::size() const {
  return is_map() || is_sequence() ? impl_->node.size() : 0;
}

Node Node::operator[](std::string_view name) const {
  const std::string path = join(impl_->key, name);
  if (is_map()) {
    const YAML::Node& self = impl_->node;  // const: a lookup must not insert
    for (const auto& kv : self)
      if (kv.first.IsScalar() && kv.first.Scalar() == name)
        return Node(make(&kv.second, impl_->file, path, impl_->line, impl_->column));
  }
  return Node(make(nullptr, impl_->file, path, impl_->line, impl_->column));
}

Node Node::operator[](std::size_t i) const {
  std::string path = impl_->key + "[" + std::to_string(i) + "]";
  if (is_sequence() && i < impl_->node.size()) {
    const YAML::Node& self = impl_->node;
    const YAML::Node item = self[i];
    return Node(make(&item, impl_->file, std::move(path), impl_->line, impl_->column));
  }
  return Node(make(nullptr, impl_->file, std::move(path), impl_->line, impl_->column));
}

std::vector<Node::Entry> Node::entries() const {
  if (!is_map()) fail("expected a mapping");
  std::vector<Entry> out;
  for (const auto& kv : impl_->node) {
    std::string name = kv.first.Scalar();
    const std::string path = join(impl_->key, name);
    out.push_back({name, Node(make(&kv.first, impl_->file, path, impl_->line, impl_->column)),
                   Node(make(&kv.second, impl_->file, path, impl_->line, impl_->column))});
  }
  return out;
}

std::vector<Node> Node::items() const {
  if (!is_sequence()) fail("expected a list");
  std::vector<Node> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back((*this)[i]);
  return out;
}

const Node& Node::expect_map(std::initializer_list<std::string_view> allowed) const {
  if (!is_map()) fail("expected a mapping");
  for (const auto& e : entries()) {
    bool ok = false;
    std::string list;
    for (const std::string_view k : allowed) {
      ok = ok || e.name == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!ok) e.key.fail("unknown key (allowed: " + list + ")");
  }
  return *this;
}

const Node& Node::require(std::string_view what) const {
  if (!defined()) fail(what);
  return *this;
}

void Node::fail(std::string_view message) const {
  throw ConfigError(*impl_->file, impl_->line, impl_->column, impl_->key, std::string(message));
}

void Node::fail_choice(const std::string& got, const std::string& list,
                       std::string_view prefix) const {
  if (prefix.empty()) fail(quote(got) + " is not one of: " + list);
  fail(std::string(prefix) + " " + quote(got) + " (expected one of: " + list + ")");
}

std::string Node::text() const {
  if (!is_scalar()) fail("expected a string");
  return impl_->node.Scalar();
}

double Node::number() const {
  if (!is_scalar()) fail("expected a number");
  double v = 0.0;
  if (!YAML::convert<double>::decode(impl_->node, v))
    fail("expected a number, got " + quote(impl_->node.Scalar()));
  if (!std::isfinite(v)) fail("must be finite, got " + quote(impl_->node.Scalar()));
  return v;
}

double Node::number(const Check& ok, std::string_view rule) const {
  const double v = number();
  if (ok && !ok(v)) {
    std::ostringstream os;
    os << rule << ", got " << v;
    fail(os.str());
  }
  return v;
}

std::int64_t Node::integer() const {
  if (!is_scalar()) fail("expected an integer");
  const std::string& s = impl_->node.Scalar();
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || p != s.data() + s.size() || s.empty())
    fail("expected an integer, got " + quote(s));
  return v;
}

std::int64_t Node::integer(std::int64_t min, std::int64_t max) const {
  const std::int64_t v = integer();
  if (v < min || v > max) {
    if (max == std::numeric_limits<std::int64_t>::max())
      fail("must be >= " + std::to_string(min) + ", got " + std::to_string(v));
    fail("must be in " + std::to_string(min) + ".." + std::to_string(max) + ", got " +
         std::to_string(v));
  }
  return v;
}

bool Node::boolean() const {
  bool b = false;
  if (!is_scalar() || !YAML::convert<bool>::decode(impl_->node, b)) fail("expected true or false");
  return b;
}

std::vector<double> Node::numbers() const {
  if (!is_sequence()) fail("expected a list of numbers");
  std::vector<double> v;
  for (const Node& n : items()) v.push_back(n.number());
  return v;
}

std::vector<std::string> Node::texts() const {
  if (!is_sequence()) fail("expected a list of strings");
  std::vector<std::string> v;
  for (const Node& n : items()) v.push_back(n.text());
  return v;
}

std::string Node::name(std::size_t max_bytes, std::string_view what) const {
  std::string s = text();
  if (!is_name(s, max_bytes))
    fail(quote(s) + " is not a valid " + std::string(what) +
         " (letters, digits, '_', '-', '.'; at most " + std::to_string(max_bytes) + " bytes)");
  return s;
}

const Node& Node::expect_list(std::size_t max_items) const {
  if (!is_sequence()) fail("expected a list");
  if (size() > max_items)
    fail("has " + std::to_string(size()) + " items, at most " + std::to_string(max_items) +
         " allowed");
  return *this;
}

std::string Node::text_or(std::string fallback) const {
  return is_null() ? std::move(fallback) : text();
}

double Node::number_or(double fallback) const {
  return is_null() ? fallback : number();
}

double Node::number_or(double fallback, const Check& ok, std::string_view rule) const {
  return is_null() ? fallback : number(ok, rule);
}

Node parse_yaml(std::string_view text, const std::string& file) {
  auto name = std::make_shared<const std::string>(file);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, e.mark.line + 1, e.mark.column + 1, "", "malformed YAML: " + e.msg);
  }
  DuplicateCheck(name).walk(root, "", 0);
  return Node(make(&root, name, "", 1, 1));
}

std::string read_input_file(const std::filesystem::path& file, std::string_view what) {
  const auto refuse = [&](const std::string& why) -> std::string {
    throw ConfigError(file.string(), 0, 0, "", why);
  };
  const std::string cap = std::to_string(kMaxInputFileBytes / 1024) + " KiB";
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);  // follows symbolic links
  if (ec || !std::filesystem::exists(st))
    refuse("cannot open " + std::string(what) + " (no such file or unreadable)");
  if (!std::filesystem::is_regular_file(st))
    refuse(std::string(what) +
           " is not a regular file (a device, FIFO or directory cannot be read)");
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!ec && size > kMaxInputFileBytes)
    refuse(std::string(what) + " is too large (" + std::to_string(size) + " bytes, at most " + cap +
           ")");
  std::ifstream in(file, std::ios::binary);
  if (!in) refuse("cannot open " + std::string(what) + " (no such file or unreadable)");
  // Read at most one byte over the cap, so that a file that grew since stat() is refused too.
  std::string text(static_cast<std::size_t>(kMaxInputFileBytes) + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) refuse("cannot read " + std::string(what));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxInputFileBytes)
    refuse(std::string(what) + " is too large (over " + cap + ")");
  return text;
}

std::string quote(std::string_view value) {
  constexpr std::size_t kShown = 60;
  std::string out = "'";
  for (const char c : value.substr(0, kShown)) {
    const auto u = static_cast<unsigned char>(c);
    out += u < 0x20 || u == 0x7f ? '?' : c;
  }
  out += "'";
  if (value.size() > kShown) {
    out.insert(out.size() - 1, "...");
    out += " (" + std::to_string(value.size()) + " bytes)";
  }
  return out;
}

bool is_name(std::string_view s, std::size_t max_bytes) {
  if (s.empty() || s.size() > max_bytes || s.front() == '.' || s.front() == '-') return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

Node load_yaml(const std::filesystem::path& file, std::string_view what) {
  return parse_yaml(read_input_file(file, what), file.string());
}

}  // namespace fbsched::config
