// The threads of the bnb planner's parallel parts (the DP, the move gains, the search passes,
// the beam), started once per planner and kept between parts: a hard step has hundreds of parts
// of tens of microseconds each (a DP solve, a beam level), and starting a thread takes ~80 us on
// the VMs we measure on. Between parts and at the barriers inside one, a thread spins for a
// while before it sleeps (a futex wait), so that short gaps cost no system call.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace eisp {

class WorkerPool {
 public:
  WorkerPool() = default;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  ~WorkerPool();

  // Runs job(i) for i = 0 .. threads - 1, job(0) on the calling thread and the others on the
  // pool's threads (started at the first run that needs them), and returns when every one has
  // returned. A job must not throw on a pool thread (that ends the program, as in a
  // std::thread); an exception of job(0) leaves run once the others are done (a job that waits
  // at arrive_and_wait for the thread that threw never is: parts with barriers must not throw).
  template <class Job>
  void run(int threads, const Job& job) {
    if (threads <= 1) {  // no pool thread runs: they read active_ only during a run
      active_ = 1;
      return job(0);
    }
    run(threads, &job, [](const void* f, int i) { (*static_cast<const Job*>(f))(i); });
  }

  // Inside a run of `threads` threads: returns once all of them have called it; the last to
  // arrive calls between() first, while the others wait (as std::barrier's completion does).
  template <class Between>
  void arrive_and_wait(const Between& between) {
    const std::uint32_t generation = barrier_generation_.load(std::memory_order_acquire);
    if (barrier_arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == active_) {
      between();
      barrier_arrived_.store(0, std::memory_order_relaxed);
      release(barrier_generation_);
    } else {
      wait_while(barrier_generation_, generation);
    }
  }
  void arrive_and_wait() {
    arrive_and_wait([] {});
  }

 private:
  using Erased = void (*)(const void*, int);
  void run(int threads, const void* job, Erased call);
  void work(int i, std::uint32_t generation) noexcept;  // a pool thread's loop
  void stop_threads();
  // Spins (then sleeps) while `word` still holds `value`; release bumps it and wakes sleepers.
  void wait_while(const std::atomic<std::uint32_t>& word, std::uint32_t value) const;
  void release(std::atomic<std::uint32_t>& word);

  std::vector<std::jthread> threads_;
  int active_ = 1;  // threads of the current run (the caller's included)
  const void* job_ = nullptr;
  Erased call_ = nullptr;
  bool stopping_ = false;
  bool spin_ = true;                                          // false with more threads than cores
  alignas(64) std::atomic<std::uint32_t> job_generation_{0};  // bumped for each run (and the stop)
  alignas(64) std::atomic<int> finished_{0};                  // pool threads done with the run
  std::atomic<std::uint32_t> finished_generation_{0};         // bumped when all of them are
  alignas(64) std::atomic<int> barrier_arrived_{0};
  std::atomic<std::uint32_t> barrier_generation_{0};
  mutable std::atomic<int> sleepers_{0};  // threads in a futex wait (release wakes them only then)
};

}  // namespace eisp
