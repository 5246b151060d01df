// A fixed-size array that starts zeroed without being written: its memory is fresh anonymous
// pages from the kernel, which arrive zero when first touched, and an array of 2 MiB or more
// asks for transparent huge pages (madvise), so that touching it costs a page fault per 2 MiB
// rather than per 4 KiB. On the virtual machines this project runs on a fault costs about
// 8 us: zero-filling the film's 12 MB (peer-cbox, 256x256) page by page took 30 ms before a
// render could start.
// Where the kernel gives no huge pages the array still costs only the pages that are used.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>

namespace gilab {

template <class T> class ZeroedArray {
    static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                  "the array's elements are its zero bytes");

  public:
    ZeroedArray() = default;
    explicit ZeroedArray(size_t n) : size_(n) {
        if (n == 0) return;
        bytes_ = n * sizeof(T);
        bool huge = bytes_ >= kHugePage;
        if (huge) bytes_ = (bytes_ + kHugePage - 1) / kHugePage * kHugePage;
        // A huge page must lie whole in the mapping: map one more, keep the aligned part.
        size_t mapped = huge ? bytes_ + kHugePage : bytes_;
        void* p = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) throw std::bad_alloc();
        char* start = static_cast<char*>(p);
        if (huge) {
            uintptr_t at = uintptr_t(start), aligned = (at + kHugePage - 1) & ~(kHugePage - 1);
            if (aligned > at) munmap(start, aligned - at);
            if (size_t tail = kHugePage - (aligned - at)) munmap((char*)aligned + bytes_, tail);
            start = reinterpret_cast<char*>(aligned);
#ifdef MADV_HUGEPAGE
            madvise(start, bytes_, MADV_HUGEPAGE); // a hint: without it, small pages
#endif
        }
        data_ = reinterpret_cast<T*>(start);
    }
    ~ZeroedArray() { release(); }
    ZeroedArray(ZeroedArray&& o) noexcept
        : data_(std::exchange(o.data_, nullptr)), size_(std::exchange(o.size_, 0)),
          bytes_(std::exchange(o.bytes_, 0)) {}
    ZeroedArray& operator=(ZeroedArray&& o) noexcept {
        if (this != &o) {
            release();
            data_ = std::exchange(o.data_, nullptr);
            size_ = std::exchange(o.size_, 0);
            bytes_ = std::exchange(o.bytes_, 0);
        }
        return *this;
    }
    ZeroedArray(const ZeroedArray&) = delete;
    ZeroedArray& operator=(const ZeroedArray&) = delete;

    T* data() { return data_; }
    const T* data() const { return data_; }
    size_t size() const { return size_; }
    T& operator[](size_t i) { return data_[i]; }
    const T& operator[](size_t i) const { return data_[i]; }

  private:
    static constexpr size_t kHugePage = size_t(2) << 20;
    void release() {
        if (data_) munmap(data_, bytes_);
        data_ = nullptr;
    }
    T* data_ = nullptr;
    size_t size_ = 0, bytes_ = 0;
};

} // namespace gilab
