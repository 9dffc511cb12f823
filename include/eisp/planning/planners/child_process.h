// Work in a child process that can be stopped at a deadline. The MILP backend runs its model
// and CBC there: CBC's model loading, its copies of the model and its heuristics' set-up do not
// look at the clock (on a 100x100 world they took 7-11 s of a 2 s step), and only a process can
// be stopped in the middle of them (docs/design.md 30).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace eisp {

// The child's end of the pipe: each send is one message, which the parent receives whole or not
// at all.
class ChildPipe {
 public:
  explicit ChildPipe(int fd) : fd_(fd) {}
  void send(std::span<const std::byte> message) const;

 private:
  int fd_;
};

struct ChildResult {
  std::vector<std::vector<std::byte>> messages;  // those that arrived whole, in the order sent
  bool finished = false;  // the work returned before the deadline (else the child was killed there)
  // The child's CPU time (all its threads): exact when it finished, else in whole clock ticks
  // (/proc/<pid>/stat just before the kill). The caller's own process clock does not count it.
  double cpu_seconds = 0;
};

// Runs work(pipe) in a forked child and returns what it sent by `deadline`, where a child still
// running is killed (SIGKILL). The child's exit is reaped later, by a later call: the kernel frees
// a large address space before the exit can be seen, and the caller need not wait for that. The child
// closes every file descriptor but 0-2 and its pipe, and _exits (no atexit handlers); of stdout
// and stderr it writes what it printed itself, never what the caller had buffered. Throws std::runtime_error with the
// work's own message if it threw, naming the signal or exit code if the child ended without finishing before the
// deadline, and if no pipe or child could be made. work runs in a copy of the caller's memory (a fork of a
// multithreaded process: only the calling thread goes on in the child), and must not wait for
// other threads.
ChildResult run_in_child(const std::function<void(const ChildPipe&)>& work,
                         std::chrono::steady_clock::time_point deadline);

// Messages of trivially copyable values: append to a buffer, then read back in the same order.
class MessageWriter {
 public:
  template <class T>
  MessageWriter& put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    append(&value, sizeof(T));
    return *this;
  }
  template <class T>
  MessageWriter& put_all(std::span<const T> values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(static_cast<std::uint64_t>(values.size()));
    append(values.data(), values.size_bytes());
    return *this;
  }
  std::span<const std::byte> bytes() const { return bytes_; }

 private:
  void append(const void* p, std::size_t n) {
    const std::size_t at = bytes_.size();
    bytes_.resize(at + n);
    if (n > 0) std::memcpy(bytes_.data() + at, p, n);
  }
  std::vector<std::byte> bytes_;
};

class MessageReader {
 public:
  explicit MessageReader(std::span<const std::byte> bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    std::memcpy(&value, take(sizeof(T)).data(), sizeof(T));
    return value;
  }
  template <class T>
  std::vector<T> get_all() {
    const auto n = get<std::uint64_t>();
    if (n > bytes_.size() / sizeof(T)) throw std::runtime_error("child message: a list runs past its end");
    std::vector<T> values(n);
    if (n > 0) std::memcpy(values.data(), take(n * sizeof(T)).data(), n * sizeof(T));
    return values;
  }

 private:
  std::span<const std::byte> take(std::size_t n) {
    if (n > bytes_.size()) throw std::runtime_error("child message: shorter than its contents");
    const auto out = bytes_.first(n);
    bytes_ = bytes_.subspan(n);
    return out;
  }
  std::span<const std::byte> bytes_;
};

}  // namespace eisp
