// Where the renderer's memory comes from: the caller's allocation callbacks, or operator
// new. Buffer<T> and Owned<T> hold what they took together with the Heap it came from, so
// each is given back to the allocator that made it (reserve() can switch allocators).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <utility>

#include "facet/allocator.hpp"

namespace facet::pipeline {

// An allocation that cannot be made: std::bad_alloc, which the API boundary turns into
// out_of_memory; built without exceptions (FACET_NO_EXCEPTIONS) the program ends instead
// (docs/design.md section 11).
[[noreturn]] inline void allocation_failed() {
#if defined(__cpp_exceptions)
  throw std::bad_alloc();
#else
  std::abort();
#endif
}

class Heap {
 public:
  Heap() = default;
  explicit Heap(const AllocatorCallbacks& callbacks)
      : callbacks_(callbacks.allocate && callbacks.deallocate ? callbacks : AllocatorCallbacks{}) {}

  // `bytes` aligned to `alignment`; throws std::bad_alloc when the allocator cannot (the
  // API boundary turns it into out_of_memory; unwinding gives back what was taken).
  void* allocate(std::size_t bytes, std::size_t alignment) const {
    if (!callbacks_.allocate) return ::operator new(bytes, std::align_val_t(alignment));
    void* p = callbacks_.allocate(bytes, alignment, callbacks_.user);
    if (!p) allocation_failed();
    return p;
  }
  void release(void* p, std::size_t bytes, std::size_t alignment) const noexcept {
    if (!p) return;
    // Unsized: clang before 19 declares sized deallocation only with -fsized-deallocation.
    if (!callbacks_.allocate) ::operator delete(p, std::align_val_t(alignment));
    else callbacks_.deallocate(p, bytes, callbacks_.user);
  }

 private:
  AllocatorCallbacks callbacks_;
};

// Cache-line alignment for every block: per-thread and per-chunk entries are 64-byte
// aligned types, and the rest gain from it.
inline constexpr std::size_t kHeapAlignment = 64;

// A fixed-size array from a Heap (what the renderer used std::vector for, without its
// hidden allocations): sized by assign(), which gives back the old block first.
template <class T>
class Buffer {
 public:
  Buffer() = default;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  ~Buffer() { reset(); }

  // n copies of `value`. The standard algorithms, not a placement new per element: for
  // trivial types they fill (value-initialized: zero) in one memset or vectorized loop,
  // where the per-element loop compiled to a byte loop over the 64 MiB store (Renderer::
  // create at 1920x1080: 158-165 ms against 169-174).
  void assign(const Heap& heap, std::size_t n, const T& value) {
    allocate(heap, n);
    std::uninitialized_fill_n(data_, n, value);
    size_ = n;
  }
  // n value-initialized elements (zeroed for plain structs).
  void assign(const Heap& heap, std::size_t n) {
    allocate(heap, n);
    std::uninitialized_value_construct_n(data_, n);
    size_ = n;
  }
  void reset() noexcept {
    for (std::size_t i = size_; i > 0; --i) data_[i - 1].~T();
    heap_.release(data_, bytes_, kHeapAlignment);
    data_ = nullptr;
    size_ = bytes_ = 0;
  }

  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  std::size_t bytes() const { return bytes_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

 private:
  static_assert(alignof(T) <= kHeapAlignment);
  void allocate(const Heap& heap, std::size_t n) {
    reset();
    if (n == 0) return;
    if (n > std::size_t(-1) / sizeof(T)) allocation_failed();
    data_ = static_cast<T*>(heap.allocate(n * sizeof(T), kHeapAlignment));
    heap_ = heap;
    bytes_ = n * sizeof(T);
  }
  T* data_ = nullptr;
  std::size_t size_ = 0, bytes_ = 0;
  Heap heap_;
};

// One object from a Heap (what std::unique_ptr was used for).
template <class T>
class Owned {
 public:
  Owned() = default;
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  Owned(Owned&& o) noexcept : p_(std::exchange(o.p_, nullptr)), heap_(o.heap_) {}
  Owned& operator=(Owned&& o) noexcept {
    if (this != &o) {
      reset();
      p_ = std::exchange(o.p_, nullptr);
      heap_ = o.heap_;
    }
    return *this;
  }
  ~Owned() { reset(); }

  template <class... Args>
  static Owned make(const Heap& heap, Args&&... args) {
    void* raw = heap.allocate(sizeof(T), kHeapAlignment);
    Owned o;
#if defined(__cpp_exceptions)
    try {
      o.p_ = ::new (raw) T(std::forward<Args>(args)...);
    } catch (...) {
      heap.release(raw, sizeof(T), kHeapAlignment);
      throw;
    }
#else
    o.p_ = ::new (raw) T(std::forward<Args>(args)...);
#endif
    o.heap_ = heap;
    return o;
  }
  void reset() noexcept {
    if (!p_) return;
    p_->~T();
    heap_.release(p_, sizeof(T), kHeapAlignment);
    p_ = nullptr;
  }

  // Hands the object over; the caller gives it back to the same heap.
  T* release() { return std::exchange(p_, nullptr); }
  T* get() const { return p_; }
  T* operator->() const { return p_; }
  T& operator*() const { return *p_; }
  explicit operator bool() const { return p_ != nullptr; }

 private:
  static_assert(alignof(T) <= kHeapAlignment);
  T* p_ = nullptr;
  Heap heap_;
};

}  // namespace facet::pipeline
