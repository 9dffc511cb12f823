// See child_process.h.
#include "eisp/planning/planners/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio_ext.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <mutex>
#include <string>

#include "eisp/process_times.h"

namespace eisp {

namespace {

using Clock = std::chrono::steady_clock;

// A frame on the pipe: its kind, its payload's length, the payload.
enum class Frame : std::uint32_t { data = 0, done = 1, error = 2 };
struct FrameHeader {
  Frame kind;
  std::uint32_t unused = 0;
  std::uint64_t length;
};

// In the child: writes all of `bytes`, or ends the child (the parent is gone or has given up).
void write_all(int fd, const void* bytes, std::size_t n) {
  const auto* p = static_cast<const char*>(bytes);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) ::_exit(3);
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

void write_frame(int fd, Frame kind, std::span<const std::byte> payload) {
  const FrameHeader header{kind, 0, payload.size()};
  write_all(fd, &header, sizeof header);
  write_all(fd, payload.data(), payload.size());
}

std::span<const std::byte> text_bytes(const char* text) {
  return {reinterpret_cast<const std::byte*>(text), std::strlen(text)};
}

// In the child: runs the work, then _exits (0 after the done frame, 1 after an error frame).
[[noreturn]] void child_main(const std::function<void(const ChildPipe&)>& work, int fd, pid_t parent) {
  // Killed with the thread that started it (it waits for the child or kills it), and alone with
  // its pipe: no other descriptor of the parent's (files being written, other children's pipes).
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(2);
  ::signal(SIGPIPE, SIG_DFL);
  if (fd > 3) ::close_range(3, static_cast<unsigned>(fd) - 1, 0);
  ::close_range(static_cast<unsigned>(fd) + 1, ~0U, 0);
  // What the parent had written to stdout and stderr but not yet flushed is the parent's to
  // write: dropped here, while what the child writes is flushed before it exits.
  ::__fpurge(stdout);
  ::__fpurge(stderr);
  // What it printed is flushed before its last frame: the caller, which returns on that frame
  // (and reaps the child later), finds the child's output written before its own.
  const auto flush = [] {
    std::fflush(stdout);
    std::fflush(stderr);
  };
  int code = 1;
  try {
    work(ChildPipe(fd));
    flush();
    const double cpu = process_cpu_seconds();  // the done frame carries the child's CPU time
    write_frame(fd, Frame::done, {reinterpret_cast<const std::byte*>(&cpu), sizeof cpu});
    code = 0;
  } catch (const std::exception& e) {
    flush();
    write_frame(fd, Frame::error, text_bytes(e.what()));
  } catch (...) {
    flush();
    write_frame(fd, Frame::error, text_bytes("an exception that is not a std::exception"));
  }
  ::_exit(code);
}

// Children that have ended or been killed but whose exits are not yet seen: each call reaps those
// that have become zombies, without waiting. Not a thread per child: a thread that ends while
// another forks can leave the child a lock of the allocator's held (AddressSanitizer's is not
// released in a child), and the child's first allocation then waits forever.
std::mutex pending_mutex;
std::vector<pid_t> pending;

void reap(pid_t pid = -1) {
  const std::lock_guard lock(pending_mutex);
  if (pid > 0) pending.push_back(pid);
  std::erase_if(pending, [](pid_t p) {
    int status = 0;
    pid_t r;
    while ((r = ::waitpid(p, &status, WNOHANG)) < 0 && errno == EINTR) {
    }
    return r != 0;  // reaped, or not ours to reap (ECHILD: SIGCHLD ignored, or reaped elsewhere)
  });
}

// How a child that ended early ended, in words.
std::string exit_text(pid_t pid) {
  int status = 0;
  pid_t r;
  while ((r = ::waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
  }
  if (r < 0) return "an unknown end (" + std::string(std::strerror(errno)) + ")";
  if (WIFSIGNALED(status))
    return "signal " + std::to_string(WTERMSIG(status)) + " (" + ::strsignal(WTERMSIG(status)) + ")";
  return "exit code " + std::to_string(WEXITSTATUS(status));
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { close(); }
  int get() const { return fd_; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

// What the parent read from the child's pipe.
struct Received {
  ChildResult result;
  bool ended = false;   // the done or error frame arrived, or the pipe closed
  bool closed = false;  // the pipe closed before either frame: the child died
  std::string error;    // the error frame's text
};

// The parent's side: reads the child's frames until its done or error frame, the pipe's end, or
// the deadline. It does nothing to the child.
Received read_frames(int fd, Clock::time_point deadline) {
  Received in;
  std::vector<std::byte> buffer;
  std::size_t parsed = 0;
  while (!in.ended) {
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero()) break;
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
    const timespec wait{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
    pollfd p{fd, POLLIN, 0};
    const int ready = ::ppoll(&p, 1, &wait, nullptr);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;  // the deadline (looked at again above)
    std::byte chunk[1 << 16];
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      in.closed = in.ended = true;
      break;
    }
    buffer.insert(buffer.end(), chunk, chunk + n);
    // Every whole frame so far.
    while (!in.ended && buffer.size() - parsed >= sizeof(FrameHeader)) {
      FrameHeader header;
      std::memcpy(&header, buffer.data() + parsed, sizeof header);
      if (buffer.size() - parsed - sizeof header < header.length) break;
      const auto* payload = buffer.data() + parsed + sizeof header;
      if (header.kind == Frame::data)
        in.result.messages.emplace_back(payload, payload + header.length);
      else if (header.kind == Frame::done) {
        in.result.finished = in.ended = true;
        if (header.length == sizeof(double)) std::memcpy(&in.result.cpu_seconds, payload, sizeof(double));
      } else
        in.error.assign(reinterpret_cast<const char*>(payload), header.length), in.ended = true;
      parsed += sizeof header + header.length;
    }
  }
  return in;
}

}  // namespace

void ChildPipe::send(std::span<const std::byte> message) const {
  write_frame(fd_, Frame::data, message);
}

ChildResult run_in_child(const std::function<void(const ChildPipe&)>& work, Clock::time_point deadline) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error("cannot make a pipe for a child process: " + std::string(std::strerror(errno)));
  Fd read_end(fds[0]), write_end(fds[1]);
  reap();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot start a child process: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    read_end.close();
    child_main(work, write_end.get(), parent);
  }
  write_end.close();
  Received in;
  try {
    in = read_frames(read_end.get(), deadline);
  } catch (...) {
    // (An error of the reading itself, such as an allocation: the child does not run on.)
    ::kill(pid, SIGKILL);
    reap(pid);
    throw;
  }
  if (in.closed) throw std::runtime_error("a child process ended before it finished its work, by " + exit_text(pid));
  if (!in.ended) {
    if (const auto stat = process_stat(pid)) in.result.cpu_seconds = stat->cpu_seconds;
    ::kill(pid, SIGKILL);
  }
  reap(pid);
  if (in.ended && !in.result.finished)
    throw std::runtime_error(in.error.empty() ? "a child process's work failed" : in.error);
  return std::move(in.result);
}

}  // namespace eisp
