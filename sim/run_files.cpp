#include "sim/run_files.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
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
  close(obstacles_);
  close(inputs_);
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
  write(obstacles_);
  write(inputs_);
}

void RunFileSink::begin(const RunHeader& header) {
  header_ = header;
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) {
    fail("cannot create " + dir_ + ": " + ec.message());
    return;
  }
  // A summary or scans from an earlier run would describe another run than the one coming.
  fs::remove(fs::path(dir_) / "summary.json", ec);
  fs::remove(fs::path(dir_) / "laser.jsonl", ec);
  std::string problem;
  if (!write_file_atomically((fs::path(dir_) / "run.json").string(),
                             run_json(header).dump(2) + "\n", problem)) {
    fail(problem);
    return;
  }
  if (!open(csv_, "trajectory.csv") || !open(jsonl_, "events.jsonl") ||
      !open(obstacles_, "obstacles.csv") || !open(inputs_, "inputs.jsonl")) {
    return;
  }
  csv_.pending = trajectory_csv_header();
  write(csv_);
  obstacles_.pending = obstacles_csv_header();
  write(obstacles_);
  next_flush_ = kSecond;
}

void RunFileSink::obstacle(const ObstacleRow& row) {
  if (!obstacles_.f) return;
  obstacles_.pending += obstacles_csv_line(header_, row);
  // Flushed with trajectory.csv, whose row() of the same tick came first.
  if (obstacles_.pending.size() >= kFlushBytes) write(obstacles_);
}

void RunFileSink::input(const RunInput& input) {
  if (!inputs_.f) return;
  // At once: inputs are few, and a run that dies keeps every one it had.
  inputs_.pending += inputs_jsonl_line(input);
  write(inputs_);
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
  close(obstacles_);
  close(inputs_);
}

// LaserFileSink ----------------------------------------------------------------------------

LaserFileSink::LaserFileSink(std::string path, int every) : path_(std::move(path)), every_(every) {
  if (every_ < 1) {
    throw std::invalid_argument("LaserFileSink: every is " + std::to_string(every) +
                                "; it keeps one scan in `every`, so it must be 1 or more");
  }
}

LaserFileSink::~LaserFileSink() {
  end();
}

void LaserFileSink::begin(const RunHeader& header) {
  header_ = header;
  seen_.assign(header.robots.size(), 0);
  f_ = std::fopen(path_.c_str(), "wb");
  if (!f_) {
    error_ = "cannot write " + path_;
    return;
  }
  std::setvbuf(f_, nullptr, _IONBF, 0);
}

void LaserFileSink::write() {
  if (!f_ || pending_.empty()) return;
  if (std::fwrite(pending_.data(), 1, pending_.size(), f_) != pending_.size()) {
    if (error_.empty()) error_ = "cannot write to " + path_;
    std::fclose(f_);
    f_ = nullptr;
  }
  pending_.clear();
}

void LaserFileSink::scan(const RobotScan& scan) {
  if (!f_) return;
  size_t& seen = seen_.at(static_cast<size_t>(scan.robot));
  if (seen++ % static_cast<size_t>(every_) != 0) return;
  pending_ += laser_jsonl_line(header_, scan);
  ++lines_;
  if (pending_.size() >= RunFileSink::kFlushBytes) write();
}

void LaserFileSink::end() {
  write();
  if (f_ && std::fclose(f_) != 0 && error_.empty()) error_ = "cannot write to " + path_;
  f_ = nullptr;
}

}  // namespace formica::sim
