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

// TrajectorySvgSink ------------------------------------------------------------------------

TrajectorySvgSink::TrajectorySvgSink(std::string path, double every)
    : path_(std::move(path)), every_(every) {}

void TrajectorySvgSink::begin(const RunHeader& header) {
  header_ = header;
  robots_.assign(header.robots.size(), Track{});
  if (!path_.empty()) {
    std::error_code ec;
    fs::remove(path_, ec);
  }
}

void TrajectorySvgSink::row(const TrajectoryRow& row) {
  min_x_ = std::min(min_x_, row.pose.x - 0.5);
  max_x_ = std::max(max_x_, row.pose.x + 0.5);
  min_z_ = std::min(min_z_, row.pose.z - 0.5);
  max_z_ = std::max(max_z_, row.pose.z + 0.5);
  Track& track = robots_.at(static_cast<size_t>(row.robot));
  track.last = {row.pose.x, row.pose.z};
  track.last_kept = track.seen % track.stride == 0;
  if (track.last_kept) track.points.push_back(track.last);
  ++track.seen;
  if (track.points.size() > kMaxPoints) {
    // Every second point, from the first: exactly the rows a doubled stride keeps.
    size_t kept = 0;
    for (size_t i = 0; i < track.points.size(); i += 2) track.points[kept++] = track.points[i];
    track.points.resize(kept);
    track.stride *= 2;
    track.last_kept = (track.seen - 1) % track.stride == 0;
  }
  // Robot k is drawn at the first row at or after k * every.
  if (row.t >= static_cast<Time>(track.bodies.size()) * from_seconds(every_)) {
    track.bodies.push_back(row.pose);
    if (track.bodies.size() > kMaxBodies) {
      every_ *= 2;
      for (Track& t : robots_) {
        size_t kept = 0;
        for (size_t i = 0; i < t.bodies.size(); i += 2) t.bodies[kept++] = t.bodies[i];
        t.bodies.resize(kept);
      }
    }
  }
}

void TrajectorySvgSink::end() {
  if (path_.empty()) return;
  write_file_atomically(path_, svg(), error_);
}

std::string TrajectorySvgSink::svg() const {
  // World X-Z seen from above with +Z up the page and +X to the left, as a robot facing
  // +Z sees it (headings turn from +Z towards +X, counter-clockwise on the page).
  double min_x = min_x_, max_x = max_x_, min_z = min_z_, max_z = max_z_;
  auto grow = [&](double x, double z, double r) {
    min_x = std::min(min_x, x - r);
    max_x = std::max(max_x, x + r);
    min_z = std::min(min_z, z - r);
    max_z = std::max(max_z, z + r);
  };
  for (const auto& d : header_.obstacles) {
    double r = d.shape == ObstacleShape::Box ? 0.5 * std::hypot(d.length, d.width) : d.radius;
    grow(d.pose.x, d.pose.z, r);
  }
  if (!std::isfinite(min_x)) return "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n";
  const double scale = 40;  // px per m
  double width = (max_x - min_x) * scale;
  double height = (max_z - min_z) * scale;
  auto px = [&](double x) { return (max_x - x) * scale; };
  auto pz = [&](double z) { return (max_z - z) * scale; };
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return std::string(b);
  };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) +
                    "\" height=\"" + num(height + 24) + "\" viewBox=\"0 0 " + num(width) + " " +
                    num(height + 24) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"#f7f7f2\"/>\n";
  svg += "<text x=\"6\" y=\"" + num(height + 16) + "\">" + header_.scenario +
         ": paths, robots every " + num(every_) + " s, 1 m = " + num(scale) + " px</text>\n";
  for (const auto& d : header_.obstacles) {
    if (d.shape == ObstacleShape::Cylinder) {
      svg += "<circle cx=\"" + num(px(d.pose.x)) + "\" cy=\"" + num(pz(d.pose.z)) + "\" r=\"" +
             num(d.radius * scale) + "\" fill=\"#888\"/>\n";
    } else {
      // A box's length runs along its heading: rotate the rectangle by the heading.
      double deg = d.pose.heading * 180 / M_PI;
      svg += "<rect x=\"" + num(px(d.pose.x) - d.width * scale / 2) + "\" y=\"" +
             num(pz(d.pose.z) - d.length * scale / 2) + "\" width=\"" + num(d.width * scale) +
             "\" height=\"" + num(d.length * scale) + "\" fill=\"#888\" transform=\"rotate(" +
             num(-deg) + " " + num(px(d.pose.x)) + " " + num(pz(d.pose.z)) + ")\"/>\n";
    }
  }
  for (size_t i = 0; i < robots_.size(); ++i) {
    const Track& track = robots_[i];
    const std::string& colour = header_.robots[i].colour;
    std::string points;
    for (const Point& p : track.points) points += num(px(p.x)) + "," + num(pz(p.z)) + " ";
    if (track.seen > 0 && !track.last_kept) {
      points += num(px(track.last.x)) + "," + num(pz(track.last.z)) + " ";
    }
    std::string bodies;
    for (const Pose& b : track.bodies) {
      double deg = b.heading * 180 / M_PI;
      bodies += "<rect x=\"" + num(px(b.x) - 0.19 * scale) + "\" y=\"" +
                num(pz(b.z) - 0.23 * scale) + "\" width=\"" + num(0.38 * scale) + "\" height=\"" +
                num(0.455 * scale) + "\" fill=\"" + colour + "\" fill-opacity=\"0.5\" stroke=\"" +
                colour + "\" transform=\"rotate(" + num(-deg) + " " + num(px(b.x)) + " " +
                num(pz(b.z)) + ")\"/>\n";
    }
    svg += "<polyline points=\"" + points + "\" fill=\"none\" stroke=\"" + colour +
           "\" stroke-width=\"1.5\"/>\n" + bodies;
    svg += "<text x=\"6\" y=\"" + num(16 + 14 * static_cast<double>(i)) + "\" fill=\"" + colour +
           "\">" + header_.robots[i].name + "</text>\n";
  }
  return svg + "</svg>\n";
}

}  // namespace formica::sim
