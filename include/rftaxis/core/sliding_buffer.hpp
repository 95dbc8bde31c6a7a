#pragma once
// A first-in first-out buffer in one contiguous vector, for windows that slide along a path:
// push_back at the back, pop_front at the front, random access in between. Popping only moves a
// start index; the live elements are moved to the start of the storage when at least as many
// dead ones lie before them and the storage is full, so every operation is O(1) amortised and,
// once the storage has grown to about twice the largest window, nothing allocates.
#include <cstddef>
#include <span>
#include <vector>

namespace rftaxis {

template <class T>
class SlidingBuffer {
 public:
  void push_back(const T& value) {
    if (data_.size() == data_.capacity() && begin_ >= data_.size() - begin_) compact();
    data_.push_back(value);
  }
  void pop_front() {
    if (++begin_ == data_.size()) clear();
  }
  void clear() {
    data_.clear();
    begin_ = 0;
  }
  std::size_t size() const { return data_.size() - begin_; }
  bool empty() const { return size() == 0; }
  const T& operator[](std::size_t i) const { return data_[begin_ + i]; }
  T& operator[](std::size_t i) { return data_[begin_ + i]; }
  const T& front() const { return data_[begin_]; }
  const T& back() const { return data_.back(); }
  const T* begin() const { return data_.data() + begin_; }
  const T* end() const { return data_.data() + data_.size(); }
  std::span<const T> view() const { return {begin(), size()}; }

 private:
  void compact() {
    data_.erase(data_.begin(), data_.begin() + static_cast<std::ptrdiff_t>(begin_));
    begin_ = 0;
  }
  std::vector<T> data_;
  std::size_t begin_ = 0;
};

}  // namespace rftaxis
