#include "nefsim/run/sweep_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

extern char** environ;

namespace nefsim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> row_arguments(const SweepSpec& spec, const SweepRow& row, const std::string& dir,
                                       const std::string& cache, bool keep_runs) {
  std::vector<std::string> a{"nefsim", "run", spec.models[row.model], "--out", dir, "--backend", row.backend, "--decoder-cache", cache};
  // A row's probes are only read if its folder is kept; writing them (a large ensemble's spike
  // raster is tens of MB) would otherwise cost the sweep more than the runs.
  if (!keep_runs) a.push_back("--summary-only");
  for (const auto& o : row.overrides) a.insert(a.end(), {"--set", o.path + "=" + o.value});
  if (row.seed) a.insert(a.end(), {"--seed", std::to_string(*row.seed)});
  if (spec.duration) a.insert(a.end(), {"--duration", format_number(*spec.duration)});
  if (spec.tdp_watts) a.insert(a.end(), {"--tdp", format_number(*spec.tdp_watts)});
  if (!spec.chip.empty()) a.insert(a.end(), {"--chip", spec.chip});
  return a;
}

// The child, with its output in dir/log.txt.
pid_t spawn_row(const std::string& exe, const std::vector<std::string>& args, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error("sweep: cannot create '" + dir + "': " + ec.message());
  // A summary left by an earlier sweep into this folder must not pass for this row's.
  fs::remove(dir + "/summary.json", ec);
  const std::string log = dir + "/log.txt";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> argv;
  for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error("sweep: cannot start '" + exe + "': " + std::strerror(rc));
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

// Reads the row's summary.json.
RowResult read_row(const std::string& dir, const std::string& backend, int wait_status) {
  RowResult r;
  const std::string path = dir + "/summary.json";
  if (!fs::exists(path)) {
    if (WIFSIGNALED(wait_status))
      r.status = "crashed: signal " + std::to_string(WTERMSIG(wait_status)) + " (" + strsignal(WTERMSIG(wait_status)) + ")";
    else
      r.status = error_from_log(dir);
    if (r.status.empty()) r.status = "failed without a message (exit status " + std::to_string(WEXITSTATUS(wait_status)) + ")";
    return r;
  }
  Json s;
  try {
    std::ifstream in(path);
    s = Json::parse(in);
  } catch (const Json::exception& e) {
    r.status = std::string("unreadable summary.json: ") + e.what();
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

}  // namespace

std::string decoder_cache_dir(const std::string& out_dir) { return out_dir + "/decoder-cache"; }

std::string row_dir(const std::string& out_dir, std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "%04zu", i);
  return out_dir + "/runs/" + name;
}

std::vector<RowResult> run_rows(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::string& out_dir,
                                std::size_t jobs, bool keep_runs, const std::string& exe) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<RowResult> results(rows.size());
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0, failed = 0;
  const auto progress = [&] {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double eta = done ? elapsed / static_cast<double>(done) * static_cast<double>(rows.size() - done) : 0.0;
    std::fprintf(stderr, "\rnefsim sweep: %zu/%zu rows done, %zu failed, elapsed %.1f s, ETA %.1f s   ", done,
                 rows.size(), failed, elapsed, eta);
    std::fflush(stderr);
  };
  progress();
  while (done < rows.size()) {
    while (next < rows.size() && running.size() < jobs) {
      const std::string dir = row_dir(out_dir, next);
      running[spawn_row(exe, row_arguments(spec, rows[next], dir, decoder_cache_dir(out_dir), keep_runs), dir)] = next;
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("sweep: waiting for a row failed: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    results[i] = read_row(row_dir(out_dir, i), rows[i].backend, status);
    failed += results[i].status != "ok";
    ++done;
    progress();
  }
  std::fprintf(stderr, "\n");
  return results;
}

}  // namespace nefsim
