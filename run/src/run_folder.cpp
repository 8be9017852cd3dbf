#include "nefsim/run/run_folder.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <utility>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {
namespace {

namespace fs = std::filesystem;

void create_folder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error("cannot create output folder '" + dir + "': " + ec.message());
}

// tuning/<ensemble>.csv: header "x,n<i>,...", one row per input.
std::string tuning_csv(const TuningCurveTable& t) {
  std::string csv = "x";
  for (const std::size_t i : t.neurons) csv += ",n" + std::to_string(i);
  csv += "\n";
  for (Eigen::Index k = 0; k < t.x.size(); ++k) {
    csv += format_number(t.x[k]);
    for (Eigen::Index j = 0; j < t.rates.cols(); ++j) {
      csv += ',';
      csv += format_number(t.rates(k, j));
    }
    csv += "\n";
  }
  return csv;
}

// probes/<name>.csv: header "t,<name>[0],...", one row per sample.
std::string probe_csv(const ProbeData& probe) {
  std::string text = "t";
  for (std::size_t i = 0; i < probe.size; ++i)
    text += "," + probe.name + "[" + std::to_string(i) + "]";
  text += "\n";
  text.reserve(text.size() + probe.samples() * (probe.size * 2 + 8));
  char buf[32];
  std::vector<double> row(probe.size);
  for (std::size_t s = 0; s < probe.samples(); ++s) {
    probe.row(s, row.data());
    // Sample times are k * dt; 12 significant digits drop the rounding noise of that product
    // ("0.009", not "0.009000000000000001") and still resolve a million steps of any dt.
    text.append(
        buf, std::to_chars(buf, buf + sizeof buf, probe.t[s], std::chars_format::general, 12).ptr);
    for (std::size_t i = 0; i < probe.size; ++i) {
      text += ',';
      text.append(buf, std::to_chars(buf, buf + sizeof buf, row[i]).ptr);
    }
    text += '\n';
  }
  return text;
}

}  // namespace

void prepare_output_folder(const std::string& dir) {
  if (dir.empty())
    throw Error("the output folder is '' (an empty path); name a folder, e.g. --out out/run");
  create_folder(dir);
  if (!fs::is_directory(dir)) throw Error("output folder '" + dir + "' is not a folder");
  // A probe file, not just an access() check: a full disk or a read-only mount fails here too.
  const std::string probe = dir + "/.nefsim-write-check." + std::to_string(::getpid());
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) throw Error("cannot write in output folder '" + dir + "': " + std::strerror(errno));
  const bool written = std::fputc('\n', f) != EOF;
  const bool closed = std::fclose(f) == 0;
  std::remove(probe.c_str());
  if (!written || !closed)
    throw Error("cannot write in output folder '" + dir + "': " + std::strerror(errno));
}

AtomicFile::AtomicFile(std::string path)
    // The process id keeps two runs writing into one folder off each other's temporary files.
    : path_(std::move(path)),
      tmp_(path_ + ".tmp." + std::to_string(::getpid())),
      file_(tmp_, std::ios::binary | std::ios::trunc) {
  if (!file_) throw Error("cannot write '" + tmp_ + "': " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    file_.close();
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::commit() {
  file_.flush();
  if (!file_) throw Error("cannot write '" + tmp_ + "': " + std::strerror(errno));
  file_.close();
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) throw Error("cannot move '" + tmp_ + "' to '" + path_ + "': " + ec.message());
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  f.out() << text;
  f.commit();
}

void write_probe_csv(const std::string& dir, const ProbeData& probe) {
  write_file_atomically(dir + "/" + probe.name + ".csv", probe_csv(probe));
}

void write_run_folder(const std::string& dir, const RunReport& report,
                      const SummaryOptions& options) {
  create_folder(dir);
  // summary.json last, listing what this run wrote: it is what readers trust.
  SummaryOptions summary = options;
  summary.files.clear();
  const auto write = [&](const std::string& path, const std::string& text) {
    write_file_atomically(dir + "/" + path, text);
    summary.files.push_back({path, text.size(), crc32(text)});
  };
  if (options.probe_files) {
    create_folder(dir + "/probes");
    for (const ProbeData& p : report.probes) write("probes/" + p.name + ".csv", probe_csv(p));
  }
  if (!report.tuning.empty()) {
    create_folder(dir + "/tuning");
    for (const TuningCurveTable& t : report.tuning)
      write("tuning/" + t.ensemble + ".csv", tuning_csv(t));
  }
  write_file_atomically(dir + "/summary.json", summary_json(report, summary));
}

}  // namespace nefsim
