#include "sweep_state.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "nefsim/core/errors.hpp"
#include "nefsim/run/run_folder.hpp"

namespace nefsim::detail {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kStateVersion = 1;

Json row_json(std::size_t i, const std::string& key, const RowResult& r) {
  Json fields = Json::object();
  for (const auto& [name, value] : r.fields) fields[name] = value;
  return Json{{"row", i},
              {"key", key},
              {"status", r.status},
              {"seed", r.seed},
              {"fields", std::move(fields)}};
}

// One line of JSON; bytes that are not UTF-8 (a row's error message may carry any) replaced.
std::string json_line(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
}

RowResult row_result(const Json& j) {
  RowResult r;
  r.done = true;
  r.status = j.at("status").get<std::string>();
  r.seed = j.at("seed").get<std::string>();
  for (const auto& [name, value] : j.at("fields").items())
    r.fields.emplace_back(name, value.get<std::string>());
  return r;
}

}  // namespace

EarlierSweep read_sweep_state(const std::string& path) {
  EarlierSweep e;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return e;
  try {
    const Json header = Json::parse(line);
    if (header.value("nefsim_sweep_state", 0) != kStateVersion) return e;
    e.build = header.at("build").get<std::string>();
  } catch (const Json::exception&) {
    return e;
  }
  while (std::getline(in, line)) {
    // A line cut short (the sweep killed while writing it, a full disk) is skipped: its row
    // runs again.
    try {
      const Json j = Json::parse(line);
      RowResult r = row_result(j);
      r.kept = true;
      e.by_key[j.at("key").get<std::string>()] = std::move(r);
    } catch (const Json::exception&) {
    }
  }
  return e;
}

SweepStateLog::SweepStateLog(std::string path, const std::string& spec_file,
                             const std::string& build, const std::vector<RowResult>& results,
                             const std::vector<std::string>& keys)
    : path_(std::move(path)), lines_(results.size()) {
  std::string text =
      json_line(Json{{"nefsim_sweep_state", kStateVersion}, {"spec", spec_file}, {"build", build}});
  for (std::size_t i = 0; i < results.size(); ++i)
    if (results[i].done) {
      const std::string line = json_line(row_json(i, keys[i], results[i]));
      lines_[i] = {static_cast<off_t>(text.size()), static_cast<std::uint32_t>(line.size())};
      text += line;
    }
  write_file_atomically(path_, text);
  size_ = static_cast<off_t>(text.size());
  fd_ = open(path_.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw Error("sweep: cannot write '" + path_ + "': " + std::strerror(errno));
}

SweepStateLog::~SweepStateLog() { close(fd_); }

void SweepStateLog::append(std::size_t i, const std::string& key, const RowResult& r) {
  const std::string line = json_line(row_json(i, key, r));
  if (line.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error("sweep: row " + std::to_string(i) + "'s result is over 4 GB");
  const ssize_t n = write(fd_, line.data(), line.size());
  if (n != static_cast<ssize_t>(line.size()))
    throw Error("sweep: cannot write '" + path_ +
                "': " + (n < 0 ? std::strerror(errno) : "the disk is full") +
                "; make room, then run the same command again to resume");
  lines_[i] = {size_, static_cast<std::uint32_t>(line.size())};
  size_ += n;
}

RowResult SweepStateLog::read(std::size_t i) const {
  const Line at = lines_.at(i);
  if (at.bytes == 0) throw Error("sweep: row " + std::to_string(i) + " is not in '" + path_ + "'");
  std::string line(at.bytes, '\0');
  const ssize_t n = pread(fd_, line.data(), line.size(), at.offset);
  if (n != static_cast<ssize_t>(line.size()))
    throw Error("sweep: cannot read row " + std::to_string(i) + " back from '" + path_ +
                "': " + (n < 0 ? std::strerror(errno) : "the file is shorter than written"));
  try {
    return row_result(Json::parse(line));
  } catch (const Json::exception& e) {
    throw Error("sweep: row " + std::to_string(i) + "'s line in '" + path_ +
                "' was changed while the sweep ran: " + e.what());
  }
}

}  // namespace nefsim::detail
