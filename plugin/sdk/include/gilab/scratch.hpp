// SPDX-License-Identifier: Apache-2.0
// Working memory a plugin reuses from tile to tile: taken when a tile starts, given back when it
// ends, so that no tile allocates it afresh.
//
// Why not a thread_local: in a shared library, a thread's first touch of a thread_local with a
// destructor registers that destructor under the dynamic loader's lock, and the host may be
// loading libraries on another thread meanwhile (gilab loads its image module beside the
// render), holding that lock for most of a third of a second. Every render thread then waits
// at its first tile.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

namespace gilab {

template <class T> class ScratchPool {
  public:
    // A T of the pool's, given back when the lease ends.
    class Lease {
      public:
        Lease(ScratchPool& pool, std::unique_ptr<T> item) : pool_(pool), item_(std::move(item)) {}
        Lease(const Lease&) = delete;
        Lease& operator=(const Lease&) = delete;
        ~Lease() { pool_.give_back(std::move(item_)); }
        T& operator*() const { return *item_; }
        T* operator->() const { return item_.get(); }

      private:
        ScratchPool& pool_;
        std::unique_ptr<T> item_;
    };

    // One that an earlier tile gave back, else a new (value-initialized) one.
    Lease take() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!free_.empty()) {
                std::unique_ptr<T> item = std::move(free_.back());
                free_.pop_back();
                return Lease(*this, std::move(item));
            }
            ++made_;
        }
        return Lease(*this, std::make_unique<T>());
    }

    // How many were made: at most the number of tiles rendered at once.
    size_t size() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return made_;
    }

  private:
    void give_back(std::unique_ptr<T> item) {
        std::lock_guard<std::mutex> lock(mutex_);
        free_.push_back(std::move(item));
    }

    mutable std::mutex mutex_;
    std::vector<std::unique_ptr<T>> free_;
    size_t made_ = 0;
};

} // namespace gilab
