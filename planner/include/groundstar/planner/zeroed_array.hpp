#pragma once
// Per-node search state over huge id spaces (an octree of 10^8 leaf slots) without paying
// for all of it.

#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>

namespace groundstar::planner {

/// A fixed-size, zero-initialised array from calloc. Large ones arrive as untouched zero
/// pages from the OS, so memory is committed only where the search writes: a plan over a
/// kilometre of terrain pays for the leaves it reaches, not for every leaf of the map.
template <class T>
class ZeroedArray {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  ZeroedArray() = default;  // empty; assign a sized one before use
  explicit ZeroedArray(std::size_t n)
      : data_(static_cast<T*>(std::calloc(n > 0 ? n : 1, sizeof(T)))) {
    if (!data_) throw std::bad_alloc();
  }
  T& operator[](std::size_t i) { return data_.get()[i]; }
  const T& operator[](std::size_t i) const { return data_.get()[i]; }

 private:
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T, Free> data_;
};

}  // namespace groundstar::planner
