#pragma once
// Per-node search state over huge id spaces (an octree of 10^8 leaf slots) without paying
// for all of it.

#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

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

/// A zero-initialised array over a huge index space, stored in pages of 2^PageBits elements
/// allocated on first access: memory grows with the pages an algorithm touches (a search's
/// neighbourhood of its route), and bytes() says how much that is. The directory costs one
/// pointer per page (2 MiB for 2^30 elements at the default 4096 per page).
template <class T, int PageBits = 12>
class PagedArray {
  static_assert(std::is_trivially_copyable_v<T>);
  static constexpr std::size_t kPage = std::size_t{1} << PageBits;

 public:
  PagedArray() = default;
  explicit PagedArray(std::size_t n) : pages_((n >> PageBits) + 1) {}

  /// Precondition: i < the size given at construction.
  T& operator[](std::size_t i) {
    std::unique_ptr<T[]>& page = pages_[i >> PageBits];
    if (!page) {
      page.reset(new T[kPage]());  // value-initialised: zeros
      ++allocated_;
    }
    return page[i & (kPage - 1)];
  }
  std::size_t bytes() const {
    return pages_.size() * sizeof(std::unique_ptr<T[]>) + allocated_ * kPage * sizeof(T);
  }

 private:
  std::vector<std::unique_ptr<T[]>> pages_;
  std::size_t allocated_ = 0;
};

}  // namespace groundstar::planner
