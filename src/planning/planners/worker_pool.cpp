// See worker_pool.h.
#include "eisp/planning/planners/worker_pool.h"

#include <algorithm>
#include <chrono>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace eisp {

namespace {

// How long a thread spins before it sleeps: longer than the serial gaps of a bnb step (a beam's
// level change, a DP solve's sub-gradient step: tens of microseconds), short enough that idle
// threads leave the cores to others.
constexpr auto kSpin = std::chrono::microseconds(200);
constexpr int kPauses = 2000;  // spins before the first yield (a few microseconds)

void pause() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

}  // namespace

WorkerPool::~WorkerPool() {
  stop_threads();
}

void WorkerPool::wait_while(const std::atomic<std::uint32_t>& word, std::uint32_t value) const {
  // With more threads than cores a spinning thread would hold the core of the one it waits for:
  // it then sleeps at once. Otherwise it spins, yielding its core after the first microseconds.
  if (spin_) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    for (int k = 1;; ++k) {
      if (word.load(std::memory_order_acquire) != value) return;
      if (k < kPauses) {
        pause();
      } else {
        std::this_thread::yield();
        if (std::chrono::steady_clock::now() > until) break;
      }
    }
  }
  // The sleepers' count and the word are both sequentially consistent: either release sees this
  // thread counted (and wakes it) or this thread sees the new value.
  sleepers_.fetch_add(1);
  while (word.load() == value) word.wait(value);
  sleepers_.fetch_sub(1);
}

void WorkerPool::release(std::atomic<std::uint32_t>& word) {
  word.fetch_add(1);
  if (sleepers_.load() > 0) word.notify_all();
}

void WorkerPool::run(int threads, const void* job, Erased call) {
  if (static_cast<int>(threads_.size()) != threads - 1) {
    stop_threads();
    spin_ = threads <= static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const std::uint32_t generation = job_generation_.load();
    for (int i = 1; i < threads; ++i) threads_.emplace_back([this, i, generation] { work(i, generation); });
  }
  job_ = job;
  call_ = call;
  active_ = threads;
  const std::uint32_t finished = finished_generation_.load();
  release(job_generation_);
  try {
    call(job, 0);
  } catch (...) {  // the other threads still use the job's data: wait for them first
    wait_while(finished_generation_, finished);
    throw;
  }
  wait_while(finished_generation_, finished);
}

void WorkerPool::work(int i, std::uint32_t generation) noexcept {
  for (;;) {
    wait_while(job_generation_, generation);
    ++generation;  // a run waits for every thread, so the generation moves by one at a time
    if (stopping_) return;
    const int others = active_ - 1;  // read now: the next run may set it once the last is done
    call_(job_, i);
    if (finished_.fetch_add(1) + 1 == others) {
      finished_.store(0);
      release(finished_generation_);
    }
  }
}

void WorkerPool::stop_threads() {
  if (threads_.empty()) return;
  stopping_ = true;
  release(job_generation_);
  threads_.clear();  // joins them
  stopping_ = false;
}

}  // namespace eisp
