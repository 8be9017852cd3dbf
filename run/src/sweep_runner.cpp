#include "nefsim/run/sweep_runner.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

extern char** environ;

namespace nefsim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kInterrupts[] = {SIGTERM, SIGINT, SIGHUP};

// While rows run, the signals that end a sweep and SIGCHLD are blocked and taken with
// sigtimedwait: no handler runs at an arbitrary point, and a SIGTERM that arrives while a table
// is being written waits until it is written. Signals the caller ignores stay ignored (a sweep
// started in the background by a script does not stop at the terminal's Ctrl-C).
class HeldSignals {
 public:
  HeldSignals() {
    sigemptyset(&interrupts_);
    for (const int sig : kInterrupts) {
      struct sigaction current {};
      sigaction(sig, nullptr, &current);
      if (current.sa_handler != SIG_IGN) sigaddset(&interrupts_, sig);
    }
    waited_ = interrupts_;
    sigaddset(&waited_, SIGCHLD);
    // With SIGCHLD ignored the kernel would reap the rows before waitpid could see them.
    struct sigaction default_action {};
    default_action.sa_handler = SIG_DFL;
    sigemptyset(&default_action.sa_mask);
    sigaction(SIGCHLD, &default_action, &old_sigchld_);
    sigprocmask(SIG_BLOCK, &waited_, &old_mask_);
  }
  ~HeldSignals() {
    sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
    sigaction(SIGCHLD, &old_sigchld_, nullptr);
  }
  HeldSignals(const HeldSignals&) = delete;
  HeldSignals& operator=(const HeldSignals&) = delete;

  /// The mask a row starts with: the caller's, not the sweep's.
  const sigset_t& child_mask() const { return old_mask_; }

  /// Waits up to `timeout` for a row to end or a signal; returns the interrupting signal, or 0.
  int wait(Clock::duration timeout) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::max(timeout, Clock::duration::zero()))
                        .count();
    const timespec ts{static_cast<time_t>(ns / 1'000'000'000),
                      static_cast<long>(ns % 1'000'000'000)};
    const int sig = sigtimedwait(&waited_, nullptr, &ts);
    return sig > 0 && sigismember(&interrupts_, sig) ? sig : 0;
  }

  /// An interrupting signal already pending, taken; else 0.
  int take_pending() {
    sigset_t pending;
    sigpending(&pending);
    for (const int sig : kInterrupts) {
      if (!sigismember(&interrupts_, sig) || !sigismember(&pending, sig)) continue;
      sigset_t one;
      sigemptyset(&one);
      sigaddset(&one, sig);
      const timespec now{0, 0};
      sigtimedwait(&one, nullptr, &now);
      return sig;
    }
    return 0;
  }

 private:
  sigset_t interrupts_{}, waited_{}, old_mask_{};
  struct sigaction old_sigchld_ {};
};

struct Child {
  std::size_t row = 0;
  pid_t pid = 0;
  std::optional<Clock::time_point> deadline;
  bool timed_out = false;
};

// The rows' processes. Destroying it kills and reaps those still running, so that an
// exception (a full disk, a row that cannot start) never leaves rows behind.
class Children {
 public:
  Children() = default;
  Children(const Children&) = delete;
  Children& operator=(const Children&) = delete;
  ~Children() { stop(); }

  void add(const Child& c) { running_.push_back(c); }
  bool empty() const { return running_.empty(); }
  std::size_t size() const { return running_.size(); }

  /// The rows whose process has ended, with their wait status. Only our own children are
  /// waited for: a program that calls the sweep may have children of its own.
  std::vector<std::pair<Child, int>> reap() {
    std::vector<std::pair<Child, int>> ended;
    for (auto it = running_.begin(); it != running_.end();) {
      int status = 0;
      if (waitpid(it->pid, &status, WNOHANG) == it->pid) {
        ended.emplace_back(*it, status);
        it = running_.erase(it);
      } else {
        ++it;
      }
    }
    return ended;
  }

  void kill_overdue(Clock::time_point now) {
    for (Child& c : running_)
      if (c.deadline && !c.timed_out && now >= *c.deadline) {
        ::kill(c.pid, SIGKILL);
        c.timed_out = true;
      }
  }

  /// How long until the next row's timeout, at most `cap`.
  Clock::duration until_next_deadline(Clock::time_point now, Clock::duration cap) const {
    for (const Child& c : running_)
      if (c.deadline && !c.timed_out) cap = std::min(cap, *c.deadline - now);
    return cap;
  }

  /// Kills every running row and waits for it, so that none outlives the sweep.
  void stop() {
    for (const Child& c : running_) ::kill(c.pid, SIGKILL);
    for (const Child& c : running_)
      while (waitpid(c.pid, nullptr, 0) < 0 && errno == EINTR) {
      }
    running_.clear();
  }

 private:
  std::vector<Child> running_;
};

// The child between fork and exec. Only async-signal-safe calls here: another thread of the
// calling program may have held a lock (malloc's) at the fork, so everything is prepared before.
[[noreturn]] void exec_row(const char* exe, char* const argv[], int log, int report, pid_t sweep,
                           const sigset_t& mask) {
  // The row dies with the sweep, even when the sweep is killed with SIGKILL.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != sweep) _exit(127);  // the sweep died before prctl: nothing would end this row
  sigprocmask(SIG_SETMASK, &mask, nullptr);
  if (dup2(log, 1) >= 0 && dup2(log, 2) >= 0) execve(exe, argv, environ);
  const int error = errno;
  [[maybe_unused]] const ssize_t written = write(report, &error, sizeof error);
  _exit(127);
}

// Starts the child with its output in dir/log.txt. Throws nefsim::Error when it cannot start.
pid_t spawn_row(const std::string& exe, const std::vector<std::string>& args,
                const std::string& dir, const sigset_t& mask) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error("sweep: cannot create '" + dir + "': " + ec.message());
  // A summary left by an earlier sweep into this folder must not pass for this row's.
  fs::remove(dir + "/summary.json", ec);
  const std::string log = dir + "/log.txt";
  const int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) throw Error("sweep: cannot write '" + log + "': " + std::strerror(errno));
  // exec's error comes back through a pipe that exec closes (O_CLOEXEC) when it succeeds.
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) {
    const int error = errno;
    close(log_fd);
    throw Error(std::string("sweep: cannot start a row: pipe: ") + std::strerror(error));
  }
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  const pid_t sweep = getpid();
  const pid_t pid = fork();
  if (pid == 0) exec_row(exe.c_str(), argv.data(), log_fd, report[1], sweep, mask);
  const int fork_error = errno;
  close(log_fd);
  close(report[1]);
  int exec_error = 0;
  ssize_t n = 0;
  if (pid > 0)
    while ((n = read(report[0], &exec_error, sizeof exec_error)) < 0 && errno == EINTR) {
    }
  close(report[0]);
  if (pid < 0)
    throw Error(std::string("sweep: cannot start a row: fork: ") + std::strerror(fork_error));
  if (n == static_cast<ssize_t>(sizeof exec_error)) {
    waitpid(pid, nullptr, 0);
    throw Error("sweep: cannot start '" + exe + "': " + std::strerror(exec_error));
  }
  return pid;
}

// The error line a failed child printed ("nefsim: error: ..."), without its prefix.
std::string error_from_log(const std::string& dir) {
  std::ifstream in(dir + "/log.txt");
  std::string line, last;
  const std::string prefix = "nefsim: error: ";
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) last = line.substr(prefix.size());
  return last;
}

using Json = nlohmann::json;

// A summary value as the table's text: numbers in their shortest exact form, null as empty.
std::string cell(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  return format_number(v.get<double>());
}

void add_object(const Json& object, const std::string& prefix, RowResult& r) {
  if (!object.is_object()) return;
  for (const auto& [key, value] : object.items())
    if (value.is_primitive()) r.fields.emplace_back(prefix + key, cell(value));
}

// Reads the row's summary.json, which must name the row (`id`) it was written for.
RowResult read_summary(const std::string& path, const std::string& backend, const std::string& id) {
  RowResult r;
  r.done = true;
  Json s;
  try {
    std::ifstream in(path);
    s = Json::parse(in);
  } catch (const Json::exception& e) {
    r.status = "unreadable " + path + ": " + e.what();
    return r;
  }
  const std::string written_for = s.contains("sweep_row") && s["sweep_row"].is_string()
                                      ? s["sweep_row"].get<std::string>()
                                      : "";
  if (written_for != id) {
    r.status = "refused " + path + ": written for sweep row '" + written_for +
               "', not for this one ('" + id +
               "'); something else writes into this folder: give the sweep a folder of its own";
    r.transient = true;
    return r;
  }
  r.status = s.contains("status") ? cell(s["status"]) : "ok";
  if (s.contains("seed")) r.seed = cell(s["seed"]);
  if (s.contains("metrics") && s["metrics"].is_object())
    for (const auto& [name, m] : s["metrics"].items()) add_object(m, name + ".", r);
  for (const char* key : {"simulated_seconds", "build_seconds", "run_seconds", "real_time_factor"})
    if (s.contains(key)) r.fields.emplace_back(key, cell(s[key]));
  if (s.contains("cpu")) add_object(s["cpu"], "", r);
  if (s.contains(backend)) add_object(s[backend], backend + ".", r);
  return r;
}

// Why a row's process ended on a signal. The OOM killer's is SIGKILL, which nothing else in
// a sweep sends a row (a timeout is recorded as such).
std::string signal_reason(int sig) {
  const std::string what = "signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  switch (sig) {
    case SIGKILL:
      return "killed: " + what +
             ", possibly out of memory (the kernel's OOM killer sends it; see dmesg)";
    case SIGSEGV:
    case SIGBUS:
    case SIGILL:
    case SIGFPE:
    case SIGABRT: return "crashed: " + what;
    default: return "killed: " + what;
  }
}

// The result of a row whose process has ended with wait status `status`.
RowResult read_row(const std::string& dir, const std::string& backend, const std::string& id,
                   const Child& c, int status, std::optional<double> timeout) {
  RowResult r;
  r.done = true;
  const std::string summary = dir + "/summary.json";
  if (c.timed_out) {
    r.status = "timed out: killed after " + format_number(timeout.value_or(0)) +
               " s (raise --timeout or the spec's timeout)";
    r.transient = true;
  } else if (fs::exists(summary)) {
    r = read_summary(summary, backend, id);
  } else if (WIFSIGNALED(status)) {
    r.status = signal_reason(WTERMSIG(status));
    r.transient = true;
  } else {
    r.status = error_from_log(dir);
    if (r.status.empty())
      r.status =
          "failed without a message (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
  }
  return r;
}

// The progress line on stderr: rows done of those this sweep runs, failed, elapsed, ETA.
class Progress {
 public:
  explicit Progress(std::size_t total) : total_(total) { print(); }
  void add(const RowResult& r) {
    ++done_;
    failed_ += r.status != "ok";
  }
  void print() const {
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0_).count();
    const double eta =
        done_ ? elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_) : 0.0;
    std::fprintf(stderr,
                 "\rnefsim sweep: %zu/%zu rows done, %zu failed, elapsed %.1f s, ETA %.1f s   ",
                 done_, total_, failed_, elapsed, eta);
    std::fflush(stderr);
  }
  void end() const { std::fprintf(stderr, "\n"); }

 private:
  Clock::time_point t0_ = Clock::now();
  std::size_t total_, done_ = 0, failed_ = 0;
};

}  // namespace

std::vector<std::string> row_command(const SweepSpec& spec, const SweepRow& row) {
  std::vector<std::string> a{"run", spec.models[row.model], "--backend", row.backend};
  for (const auto& o : row.overrides) a.insert(a.end(), {"--set", o.path + "=" + o.value});
  if (row.seed) a.insert(a.end(), {"--seed", std::to_string(*row.seed)});
  if (spec.duration) a.insert(a.end(), {"--duration", format_number(*spec.duration)});
  if (spec.tdp_watts) a.insert(a.end(), {"--tdp", format_number(*spec.tdp_watts)});
  if (!spec.chip.empty()) a.insert(a.end(), {"--chip", spec.chip});
  return a;
}

std::string decoder_cache_dir(const std::string& out_dir) { return out_dir + "/decoder-cache"; }

std::string row_dir(const std::string& out_dir, std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "%04zu", i);
  return out_dir + "/runs/" + name;
}

int run_rows(const SweepSpec& spec, const std::vector<SweepRow>& rows,
             std::vector<RowResult>& results, const RowRunOptions& o,
             const std::function<void(std::size_t)>& finished) {
  if (o.row_ids.size() != rows.size() || results.size() != rows.size())
    throw Error("sweep: run_rows needs one row id and one result per row");
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (!results[i].done) todo.push_back(i);
  HeldSignals signals;
  Children children;
  Progress progress(todo.size());
  const auto start = [&](std::size_t i) {
    const std::string dir = row_dir(o.out_dir, i);
    std::vector<std::string> args{"nefsim"};
    const std::vector<std::string> command = row_command(spec, rows[i]);
    args.insert(args.end(), command.begin(), command.end());
    args.insert(args.end(), {"--out", dir, "--decoder-cache", decoder_cache_dir(o.out_dir),
                             "--sweep-row", o.row_ids[i]});
    // A row's probes are only read if its folder is kept; writing them (a large ensemble's
    // spike raster is tens of MB) would otherwise cost the sweep more than the runs.
    if (!o.keep_runs) args.emplace_back("--summary-only");
    Child c{i, spawn_row(o.executable, args, dir, signals.child_mask()), std::nullopt, false};
    if (o.timeout_seconds)
      c.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(*o.timeout_seconds));
    children.add(c);
  };
  std::size_t next = 0;
  for (;;) {
    while (next < todo.size() && children.size() < o.jobs) start(todo[next++]);
    if (children.empty()) break;
    int sig = signals.wait(children.until_next_deadline(Clock::now(), std::chrono::seconds(1)));
    const auto ended = children.reap();
    // Checked after reaping: a Ctrl-C reaches the rows too (they share the sweep's process
    // group), and a row it ended stopped with the sweep; it did not fail.
    if (!sig) sig = signals.take_pending();
    for (const auto& [child, status] : ended) {
      if (sig && WIFSIGNALED(status) && !child.timed_out) continue;
      const std::size_t i = child.row;
      results[i] = read_row(row_dir(o.out_dir, i), rows[i].backend, o.row_ids[i], child, status,
                            o.timeout_seconds);
      progress.add(results[i]);
      finished(i);
    }
    progress.print();
    if (sig) {
      children.stop();
      progress.end();
      return sig;
    }
    children.kill_overdue(Clock::now());
  }
  progress.end();
  return 0;
}

}  // namespace nefsim
