#include "es/sweep/executor.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>

#include "es/core/error.hpp"
#include "es/core/text_file.hpp"

namespace es::sweep {
namespace {

struct Active {
  const RunSpec* run;
  int lock_fd;
};

/// Opens and locks DIR/lock. Returns -1 if another process holds it and `wait` is false.
int lock_run(const std::filesystem::path& dir, bool wait) {
  std::filesystem::create_directories(dir);
  const int fd = ::open((dir / "lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + (dir / "lock").string() + ": " + std::strerror(errno));
  while (::flock(fd, LOCK_EX | (wait ? 0 : LOCK_NB)) != 0) {
    if (errno == EINTR) continue;
    ::close(fd);
    if (errno == EWOULDBLOCK) return -1;
    throw std::runtime_error("cannot lock " + (dir / "lock").string() + ": " + std::strerror(errno));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The pid is for people looking at a stuck run; the lock itself is what counts.
  }
  return fd;
}

std::string describe_exit(int status) {
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    return "the run process was killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  }
  return "the run process exited with code " + std::to_string(WEXITSTATUS(status)) + " without a result";
}

std::string format_duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

class Progress {
 public:
  Progress(const ExecuteOptions& options, std::size_t total)
      : options_(options), total_(total), start_(std::chrono::steady_clock::now()) {}

  void finished(const RunSpec& run, const RunRecord& record, std::size_t done, std::size_t ran, std::size_t failed) {
    if (options_.progress == nullptr) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::size_t left = total_ - done;
    const std::string eta = ran > 0 ? format_duration(elapsed / static_cast<double>(ran) * static_cast<double>(left)) : "?";
    std::ostream& out = *options_.progress;
    if (options_.progress_is_terminal) {
      out << "\r\033[K[" << done << "/" << total_ << "] failures " << failed << ", ETA " << eta << "  " << run.id
          << (done == total_ ? "\n" : "") << std::flush;
    } else {
      out << "es-sweep: [" << done << "/" << total_ << "] " << run.id << " " << record.status
          << (record.reason.empty() ? "" : " (" + record.reason + ")") << "; failures " << failed << ", ETA " << eta
          << "\n"
          << std::flush;
    }
  }

 private:
  const ExecuteOptions& options_;
  std::size_t total_;
  std::chrono::steady_clock::time_point start_;
};

/// The child: its stdout and stderr go to the run's log, it runs, it leaves without unwinding the
/// parent's state (no atexit handlers, no flushing of inherited buffers).
[[noreturn]] void child_main(const RunSpec& run, const std::filesystem::path& dir, const RunFunction& function) {
  const int log_fd = ::open((dir / "log.txt").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (log_fd >= 0) {
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    ::close(log_fd);
  }
  int code = 0;
  try {
    run_one(run, dir, function);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "es-sweep: cannot record the run: %s\n", e.what());
    code = 1;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::_exit(code);
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  std::int64_t index = -1, count = 0;
  if (slash == std::string::npos || !parse_int64(text.substr(0, slash), index) ||
      !parse_int64(text.substr(slash + 1), count) || count < 1 || index < 0 || index >= count) {
    throw InputError("--shard", 0, text, "K/N with 0 <= K < N");
  }
  return {static_cast<std::size_t>(index), static_cast<std::size_t>(count)};
}

ExecuteSummary execute(const std::filesystem::path& sweep_dir, const Plan& plan, const RunFunction& function,
                       const ExecuteOptions& options) {
  ExecuteSummary summary;
  std::deque<const RunSpec*> pending;
  std::vector<const RunSpec*> selected;
  if (options.only != nullptr) {
    for (std::size_t i = 0; i < options.only->size(); ++i) {
      if (i % options.shard.count == options.shard.index) selected.push_back(&plan.runs.at((*options.only)[i]));
    }
  } else {
    for (const auto& run : plan.runs) {
      if (options.shard.contains(run)) selected.push_back(&run);
    }
  }
  for (const RunSpec* selected_run : selected) {
    const RunSpec& run = *selected_run;
    ++summary.total;
    if (auto record = read_record(run_dir(sweep_dir, run), run.key)) {
      ++summary.skipped;
      if (record->status != "ok") ++summary.failed;
    } else {
      pending.push_back(&run);
    }
  }
  Progress progress(options, summary.total);
  std::size_t done = summary.skipped;
  const std::size_t jobs = static_cast<std::size_t>(std::max(1, options.jobs));
  std::map<pid_t, Active> active;
  // Runs that another sweep holds are waited for at the end, so this call returns with every run
  // of the shard finished whoever ran it.
  std::deque<const RunSpec*> held_elsewhere;

  auto finish = [&](const RunSpec& run, int lock_fd, const std::optional<int>& wait_status, bool ran_here) {
    const std::filesystem::path dir = run_dir(sweep_dir, run);
    std::optional<RunRecord> record = read_record(dir, run.key);
    if (!record) {
      RunRecord failure;
      failure.key = run.key;
      failure.id = run.id;
      failure.status = "failed";
      failure.reason = wait_status ? describe_exit(*wait_status) : "no result";
      write_record(dir, failure);
      record = failure;
    }
    ::close(lock_fd);
    ++done;
    if (ran_here) ++summary.ran;
    if (record->status != "ok") ++summary.failed;
    progress.finished(run, *record, done, summary.ran, summary.failed);
  };

  auto start = [&](const RunSpec& run, bool wait_for_lock) -> bool {
    const std::filesystem::path dir = run_dir(sweep_dir, run);
    const int lock_fd = lock_run(dir, wait_for_lock);
    if (lock_fd < 0) return false;
    if (read_record(dir, run.key)) {  // finished by another sweep while we were getting here
      ::close(lock_fd);
      ++summary.skipped;
      ++done;
      if (read_record(dir, run.key)->status != "ok") ++summary.failed;
      return true;
    }
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(lock_fd);
      throw std::runtime_error(std::string("cannot fork a run process: ") + std::strerror(errno));
    }
    if (pid == 0) {
      for (const auto& [other, held] : active) ::close(held.lock_fd);  // hold only our own run's lock
      child_main(run, dir, function);
    }
    active.emplace(pid, Active{&run, lock_fd});
    return true;
  };

  auto reap_one = [&]() {
    int status = 0;
    pid_t pid;
    do {
      pid = ::waitpid(-1, &status, 0);
    } while (pid < 0 && errno == EINTR);
    if (pid < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    const auto it = active.find(pid);
    if (it == active.end()) return;  // not one of ours
    const Active finished = it->second;
    active.erase(it);
    finish(*finished.run, finished.lock_fd, status, true);
  };

  while (!pending.empty() || !active.empty()) {
    while (!pending.empty() && active.size() < jobs) {
      const RunSpec* run = pending.front();
      pending.pop_front();
      if (!start(*run, false)) held_elsewhere.push_back(run);
    }
    if (!active.empty()) reap_one();
    if (pending.empty() && active.empty() && !held_elsewhere.empty()) {
      // Blocks until the other sweep lets go; then the run is either finished or ours to run.
      const RunSpec* run = held_elsewhere.front();
      held_elsewhere.pop_front();
      start(*run, true);
    }
  }
  return summary;
}

}  // namespace es::sweep
