// tribofix batch: the child processes (fork/exec of this executable), their logs and locks, and
// forwarding SIGINT / SIGTERM to them (model/run/batch.h).
#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

#include "model/run/batch.h"

namespace tribofix::run::batch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  UniqueFd& operator=(UniqueFd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = other.fd_;
      other.fd_ = -1;
    }
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd() { reset(); }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  int get() const { return fd_; }
  bool ok() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

// A started child. If it is still running when destroyed (an exception unwound past it), it is
// asked to stop (SIGTERM: the run writes its restart) and waited for, so no run is left behind.
class ChildProcess {
 public:
  explicit ChildProcess(pid_t pid) : pid_(pid), start_(Clock::now()) {}
  ChildProcess(ChildProcess&& other) noexcept : pid_(other.pid_), start_(other.start_) { other.pid_ = -1; }
  ChildProcess& operator=(ChildProcess&& other) noexcept {
    if (this != &other) {
      stop_and_wait();
      pid_ = other.pid_;
      start_ = other.start_;
      other.pid_ = -1;
    }
    return *this;
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() { stop_and_wait(); }
  pid_t pid() const { return pid_; }
  void signal(int signal_number) const {
    if (pid_ > 0) ::kill(pid_, signal_number);
  }
  // Non-blocking; the result once the child has ended.
  std::optional<ChildResult> poll() {
    if (pid_ <= 0) return std::nullopt;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == 0 || (r < 0 && errno == EINTR)) return std::nullopt;
    ChildResult result;
    result.wall_seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    if (r < 0) {
      result.exited = true;
      result.code = 127;  // lost (ECHILD): reported as a failure
    } else if (WIFEXITED(status)) {
      result.exited = true;
      result.code = WEXITSTATUS(status);
    } else {
      result.exited = false;
      result.code = WIFSIGNALED(status) ? WTERMSIG(status) : -1;
    }
    pid_ = -1;
    return result;
  }

 private:
  void stop_and_wait() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }
  pid_t pid_ = -1;
  Clock::time_point start_;
};

// SIGINT / SIGTERM while children run: counted, not acted on in the handler.
volatile std::sig_atomic_t g_signal_count = 0;
volatile std::sig_atomic_t g_last_signal = 0;
extern "C" void batch_signal_handler(int signal_number) {
  g_last_signal = signal_number;
  g_signal_count = g_signal_count + 1;
}

class SignalForwardGuard {
 public:
  SignalForwardGuard() {
    g_signal_count = 0;
    g_last_signal = 0;
    struct sigaction action {};
    action.sa_handler = batch_signal_handler;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;  // no SA_RESTART: the sleep between polls is cut short
    ::sigaction(SIGINT, &action, &previous_int_);
    ::sigaction(SIGTERM, &action, &previous_term_);
  }
  ~SignalForwardGuard() {
    ::sigaction(SIGINT, &previous_int_, nullptr);
    ::sigaction(SIGTERM, &previous_term_, nullptr);
  }
  SignalForwardGuard(const SignalForwardGuard&) = delete;
  SignalForwardGuard& operator=(const SignalForwardGuard&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

// The environment the children get: the one this process was started with (/proc/self/environ,
// before MPI_Init added its own variables), without the variables of an MPI launcher, so that each
// child is a singleton MPI run of its own. Falls back to the current environment.
std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  std::ifstream in("/proc/self/environ", std::ios::binary);
  const std::string all{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!all.empty()) {
    std::size_t start = 0;
    while (start < all.size()) {
      std::size_t end = all.find('\0', start);
      if (end == std::string::npos) end = all.size();
      if (end > start) env.push_back(all.substr(start, end - start));
      start = end + 1;
    }
  } else {
    for (char** e = ::environ; e && *e; ++e) env.emplace_back(*e);
  }
  std::vector<std::string> kept;
  for (const std::string& v : env) {
    const bool launcher = v.rfind("PMIX_", 0) == 0 || v.rfind("PMI_", 0) == 0 ||
                          (v.rfind("OMPI_", 0) == 0 && v.rfind("OMPI_MCA_", 0) != 0);
    if (!launcher) kept.push_back(v);
  }
  return kept;
}

std::vector<char*> c_strings(std::vector<std::string>& strings) {
  std::vector<char*> out;
  out.reserve(strings.size() + 1);
  for (std::string& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

std::string now_text() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&t, &tm);
  char buffer[64];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S", &tm);
  return buffer;
}

// Starts argv in dir with stdout and stderr appended to log and stdin from /dev/null. keep_fd
// (>= 0) stays open in the child. Returns the pid, or -1 with error set.
pid_t spawn(const fs::path& dir, std::vector<std::string> argv, const fs::path& log, int keep_fd,
            std::string& error) {
  UniqueFd log_fd(::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644));
  if (!log_fd.ok()) {
    error = "cannot open " + log.string() + ": " + errno_text(errno);
    return -1;
  }
  UniqueFd null_fd(::open("/dev/null", O_RDONLY | O_CLOEXEC));
  std::string header = "==== tribofix batch " + now_text() + ":";
  for (const std::string& a : argv) header += " " + a;
  write_all(log_fd.get(), header + "\n");

  // Everything the child touches is prepared before fork: between fork and exec only
  // async-signal-safe calls.
  std::vector<std::string> env = child_environment();
  std::vector<char*> env_c = c_strings(env);
  std::vector<char*> argv_c = c_strings(argv);
  const std::string dir_text = dir.string();
  const std::string exec_failed = "tribofix batch: cannot start " + argv.front() + "\n";

  const pid_t pid = ::fork();
  if (pid < 0) {
    error = std::string("fork failed: ") + errno_text(errno);
    return -1;
  }
  if (pid == 0) {
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    if (::chdir(dir_text.c_str()) != 0) ::_exit(127);
    if (null_fd.ok()) ::dup2(null_fd.get(), 0);
    ::dup2(log_fd.get(), 1);
    ::dup2(log_fd.get(), 2);
    if (keep_fd >= 0) ::fcntl(keep_fd, F_SETFD, 0);  // inherited: an orphaned run keeps its lock
    ::execve(argv_c.front(), argv_c.data(), env_c.data());
    const ssize_t ignored = ::write(2, exec_failed.data(), exec_failed.size());
    (void)ignored;
    ::_exit(127);
  }
  return pid;
}

}  // namespace

std::optional<FileLock> FileLock::try_lock(const fs::path& file, std::string& error) {
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = "cannot open the lock file " + file.string() + ": " + errno_text(errno);
    return std::nullopt;
  }
  FileLock lock(fd);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    error = errno == EWOULDBLOCK ? file.parent_path().string() + " is in use by another tribofix batch or one of its runs"
                                 : "cannot lock " + file.string() + ": " + errno_text(errno);
    return std::nullopt;
  }
  return lock;
}

FileLock& FileLock::operator=(FileLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last fd of the open file releases the flock
}

bool interrupted() { return g_signal_count != 0; }

fs::path self_executable() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "/proc/self/exe";
  return exe;
}

int run_children(const std::vector<ChildSpec>& specs, int jobs,
                 const std::function<void(std::size_t, const ChildOutcome&)>& on_done) {
  const SignalForwardGuard signals;
  struct Running {
    std::size_t index;
    ChildProcess process;
  };
  std::vector<Running> running;
  std::size_t next = 0;
  std::sig_atomic_t forwarded = 0;
  const std::size_t max_jobs = static_cast<std::size_t>(jobs < 1 ? 1 : jobs);
  while (true) {
    if (g_signal_count != forwarded) {
      forwarded = g_signal_count;
      for (const Running& r : running) r.process.signal(g_last_signal);
    }
    while (g_signal_count == 0 && running.size() < max_jobs && next < specs.size()) {
      const std::size_t index = next++;
      const ChildSpec& spec = specs[index];
      std::string error;
      const pid_t pid = spawn(spec.dir, spec.argv, spec.log, spec.lock_fd, error);
      if (pid < 0) {
        std::ofstream(spec.log, std::ios::app) << "tribofix batch: " << error << "\n";
        ChildOutcome failed;
        failed.started = true;
        failed.result.exited = true;
        failed.result.code = 127;
        on_done(index, failed);
        continue;
      }
      running.push_back(Running{index, ChildProcess(pid)});
    }
    if (running.empty()) break;
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      if (std::optional<ChildResult> result = it->process.poll()) {
        const std::size_t index = it->index;
        it = running.erase(it);
        reaped = true;
        on_done(index, ChildOutcome{true, *result});
      } else {
        ++it;
      }
    }
    if (!reaped) {
      const timespec pause{0, 50'000'000};  // 50 ms; a signal cuts it short
      ::nanosleep(&pause, nullptr);
    }
  }
  for (; next < specs.size(); ++next) on_done(next, ChildOutcome{});
  return g_signal_count != 0 ? static_cast<int>(g_last_signal) : 0;
}

int run_helper(const std::vector<std::string>& argv, const fs::path& log) {
  std::string error;
  const pid_t pid = spawn(log.parent_path(), argv, log, -1, error);
  if (pid < 0) {
    std::ofstream(log, std::ios::app) << "tribofix batch: " << error << "\n";
    return -1;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace tribofix::run::batch
