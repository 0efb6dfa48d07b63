// SPDX-License-Identifier: Apache-2.0
#pragma once
// msg::Bounded<T, N>: the storage of an IDL `sequence<T, N>` in fbsched's
// message structs. Up to N elements live inside the object (no heap), so
// writing, queueing and taking a message allocates nothing on the hot path.
// Past N it moves its elements to the heap instead of failing: a sample over
// its IDL bound must still be representable, so that the transport can
// reject it with Errc::bound_exceeded (validate.cpp) rather than truncate.
//
// The interface is the part of std::vector that messages use; iterators are
// pointers, the elements are contiguous in either mode.

#include <algorithm>
#include <array>
#include <cstddef>
#include <initializer_list>
#include <iterator>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace fbsched::msg {

template <class T, std::size_t N>
class Bounded {
  static_assert(N > 0, "an IDL bound is positive");

 public:
  using value_type = T;
  using size_type = std::size_t;
  using difference_type = std::ptrdiff_t;
  using reference = T&;
  using const_reference = const T&;
  using pointer = T*;
  using const_pointer = const T*;
  using iterator = T*;
  using const_iterator = const T*;

  static constexpr std::size_t bound = N;

  // User-provided, so that value-initialisation does not zero all N elements.
  Bounded() noexcept {}  // NOLINT(modernize-use-equals-default)
  Bounded(std::initializer_list<T> init) { assign(init.begin(), init.end()); }
  Bounded(std::size_t n, const T& value) { assign(n, value); }
  explicit Bounded(std::size_t n) { resize(n); }
  template <std::input_iterator It>
  Bounded(It first, It last) {
    assign(first, last);
  }
  /// From any contiguous range of T (a std::vector, a std::span, another Bounded).
  Bounded(std::span<const T> s) {
    assign(s.begin(), s.end());
  }  // NOLINT(google-explicit-constructor)
  Bounded(const std::vector<T>& v)
      : Bounded(std::span<const T>(v)) {}  // NOLINT(google-explicit-constructor)

  // Copies and moves touch only the elements in use, not all N.
  Bounded(const Bounded& o) { assign(o.begin(), o.end()); }
  Bounded(Bounded&& o) noexcept(std::is_nothrow_move_assignable_v<T>) { take(std::move(o)); }
  Bounded& operator=(const Bounded& o) {
    if (this != &o) assign(o.begin(), o.end());
    return *this;
  }
  Bounded& operator=(Bounded&& o) noexcept(std::is_nothrow_move_assignable_v<T>) {
    if (this != &o) take(std::move(o));
    return *this;
  }
  Bounded& operator=(std::initializer_list<T> init) {
    assign(init.begin(), init.end());
    return *this;
  }
  Bounded& operator=(const std::vector<T>& v) {
    assign(v.begin(), v.end());
    return *this;
  }
  ~Bounded() = default;

  /// A std::vector with the same elements (allocates: not for the hot path).
  [[nodiscard]] std::vector<T> to_vector() const { return std::vector<T>(begin(), end()); }
  operator std::vector<T>() const { return to_vector(); }  // NOLINT(google-explicit-constructor)

  [[nodiscard]] std::size_t size() const noexcept { return heap_mode_ ? heap_.size() : n_; }
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }
  /// N while the elements are inline, more once they moved to the heap.
  [[nodiscard]] std::size_t capacity() const noexcept { return heap_mode_ ? heap_.capacity() : N; }
  [[nodiscard]] static constexpr std::size_t max_size() noexcept { return SIZE_MAX / sizeof(T); }
  /// True while no heap storage is in use (size() <= N, and never grew past N since the last
  /// clear()).
  [[nodiscard]] bool is_inline() const noexcept { return !heap_mode_; }

  [[nodiscard]] T* data() noexcept { return heap_mode_ ? heap_.data() : inline_.data(); }
  [[nodiscard]] const T* data() const noexcept {
    return heap_mode_ ? heap_.data() : inline_.data();
  }
  [[nodiscard]] T* begin() noexcept { return data(); }
  [[nodiscard]] T* end() noexcept { return data() + size(); }
  [[nodiscard]] const T* begin() const noexcept { return data(); }
  [[nodiscard]] const T* end() const noexcept { return data() + size(); }
  [[nodiscard]] const T* cbegin() const noexcept { return begin(); }
  [[nodiscard]] const T* cend() const noexcept { return end(); }

  T& operator[](std::size_t i) noexcept { return data()[i]; }
  const T& operator[](std::size_t i) const noexcept { return data()[i]; }
  T& at(std::size_t i) {
    if (i >= size()) throw std::out_of_range("msg::Bounded::at");
    return data()[i];
  }
  [[nodiscard]] const T& at(std::size_t i) const {
    if (i >= size()) throw std::out_of_range("msg::Bounded::at");
    return data()[i];
  }
  T& front() noexcept { return data()[0]; }
  const T& front() const noexcept { return data()[0]; }
  T& back() noexcept { return data()[size() - 1]; }
  const T& back() const noexcept { return data()[size() - 1]; }

  /// Back to inline storage (inline elements are reset, so no stale value keeps a resource).
  void clear() noexcept {
    if constexpr (!std::is_trivially_copyable_v<T>)
      for (std::size_t i = 0; i < n_; ++i) inline_[i] = T{};
    heap_.clear();
    heap_mode_ = false;
    n_ = 0;
  }
  void push_back(const T& v) { emplace_back(v); }
  void push_back(T&& v) { emplace_back(std::move(v)); }
  template <class... A>
  T& emplace_back(A&&... args) {
    if (!heap_mode_ && n_ < N) {
      inline_[n_] = T(std::forward<A>(args)...);
      return inline_[n_++];
    }
    spill();
    return heap_.emplace_back(std::forward<A>(args)...);
  }
  void pop_back() noexcept {
    if (heap_mode_)
      heap_.pop_back();
    else
      inline_[--n_] = T{};
  }
  void resize(std::size_t n) { resize(n, T{}); }
  void resize(std::size_t n, const T& value) {
    if (!heap_mode_ && n <= N) {
      for (std::size_t i = n_; i < n; ++i) inline_[i] = value;
      for (std::size_t i = n; i < n_; ++i) inline_[i] = T{};
      n_ = n;
      return;
    }
    spill();
    heap_.resize(n, value);
  }
  void reserve(std::size_t n) {
    if (n > N) {
      spill();
      heap_.reserve(n);
    }
  }
  void assign(std::size_t n, const T& value) {
    clear();
    resize(n, value);
  }
  template <std::input_iterator It>
  void assign(It first, It last) {
    if constexpr (std::random_access_iterator<It>) {
      const auto n = static_cast<std::size_t>(std::distance(first, last));
      if (n <= N) {
        clear();
        std::copy(first, last, inline_.begin());
        n_ = n;
        return;
      }
      clear();
      heap_mode_ = true;
      heap_.assign(first, last);
    } else {
      clear();
      for (; first != last; ++first) emplace_back(*first);
    }
  }
  void assign(std::initializer_list<T> init) { assign(init.begin(), init.end()); }

  friend bool operator==(const Bounded& a, const Bounded& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  void spill() {
    if (heap_mode_) return;
    std::vector<T> h;
    h.reserve(std::max<std::size_t>(2 * N, n_ + 1));
    for (std::size_t i = 0; i < n_; ++i) h.push_back(std::move(inline_[i]));
    clear();
    heap_ = std::move(h);
    heap_mode_ = true;
  }
  void take(Bounded&& o) {
    if (o.heap_mode_) {
      clear();
      heap_ = std::move(o.heap_);
      heap_mode_ = true;
    } else {
      clear();
      std::move(o.inline_.begin(), o.inline_.begin() + o.n_, inline_.begin());
      n_ = o.n_;
    }
    o.clear();
  }

  // Not value-initialised: only the first n_ elements are ever read, and zeroing
  // N elements on every construction (e.g. a 256-point PlantTrace) costs more than the data.
  std::array<T, N> inline_;
  std::size_t n_ = 0;
  bool heap_mode_ = false;
  std::vector<T> heap_;
};

}  // namespace fbsched::msg
