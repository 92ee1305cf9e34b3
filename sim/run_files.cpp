#include "sim/run_files.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace formica::sim {

namespace fs = std::filesystem;

bool write_file_atomically(const std::string& path, const std::string& text, std::string& error) {
  // Write beside the target, then rename over it: a killed run leaves either the old
  // file or the new one, never half of one.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      error = "cannot write " + tmp;
      return false;
    }
    out << text;
    out.flush();
    if (!out) {
      error = "cannot write " + tmp;
      return false;
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    error = "cannot rename " + tmp + ": " + ec.message();
    return false;
  }
  return true;
}

// RunFileSink ------------------------------------------------------------------------------

RunFileSink::RunFileSink(std::string dir) : dir_(std::move(dir)) {}

RunFileSink::~RunFileSink() {
  close(csv_);
  close(jsonl_);
}

void RunFileSink::fail(const std::string& what) {
  if (error_.empty()) error_ = what;
}

bool RunFileSink::open(File& file, const std::string& name) {
  const std::string path = (fs::path(dir_) / name).string();
  file.f = std::fopen(path.c_str(), "wb");
  if (!file.f) {
    fail("cannot write " + path);
    return false;
  }
  // Unbuffered: each write() below hands the kernel whole lines in one call.
  std::setvbuf(file.f, nullptr, _IONBF, 0);
  return true;
}

void RunFileSink::write(File& file) {
  if (!file.f || file.pending.empty()) return;
  if (std::fwrite(file.pending.data(), 1, file.pending.size(), file.f) != file.pending.size()) {
    fail("cannot write to " + dir_);
    std::fclose(file.f);
    file.f = nullptr;
  }
  file.pending.clear();
}

void RunFileSink::close(File& file) {
  write(file);
  if (file.f && std::fclose(file.f) != 0) fail("cannot write to " + dir_);
  file.f = nullptr;
}

void RunFileSink::flush() {
  write(csv_);
  write(jsonl_);
}

void RunFileSink::begin(const RunHeader& header) {
  header_ = header;
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) {
    fail("cannot create " + dir_ + ": " + ec.message());
    return;
  }
  // A summary from an earlier run would describe other rows than the ones coming.
  fs::remove(fs::path(dir_) / "summary.json", ec);
  if (!open(csv_, "trajectory.csv") || !open(jsonl_, "events.jsonl")) return;
  csv_.pending = trajectory_csv_header();
  write(csv_);
  next_flush_ = kSecond;
}

void RunFileSink::row(const TrajectoryRow& row) {
  if (!csv_.f) return;
  csv_.pending += trajectory_csv_line(header_, row);
  if (row.t >= next_flush_ || csv_.pending.size() >= kFlushBytes) {
    flush();
    next_flush_ = row.t + kSecond;
  }
}

void RunFileSink::event(const RunEvent& event) {
  if (!jsonl_.f) return;
  jsonl_.pending += events_jsonl_line(event);
  if (jsonl_.pending.size() >= kFlushBytes) write(jsonl_);
}

void RunFileSink::summary(const RunSummary& summary) {
  // The trajectory and the events are complete on disk before the summary appears.
  flush();
  if (!error_.empty()) return;
  std::string problem;
  if (!write_file_atomically((fs::path(dir_) / "summary.json").string(),
                             summary.to_json().dump(2) + "\n", problem)) {
    fail(problem);
  }
}

void RunFileSink::end() {
  close(csv_);
  close(jsonl_);
}

}  // namespace formica::sim
