// The files of a run (docs/runs.md), written while it runs.
//
//   RunFileSink files("out/paper");       // run.json, trajectory.csv, ..., summary.json
//   TrajectorySvgSink picture("out/paper/trajectory.svg");
//   runner.add_sink(files);
//   runner.add_sink(picture);
//   runner.run();
//   runner.finish();
//   if (!files.error().empty()) ...
//
// trajectory.csv and events.jsonl are appended as the run goes and flushed in whole lines
// (every simulated second, and whenever 64 KiB are waiting), so a live reader, a stopped
// run and a killed one all find the run so far, ending at a line. summary.json and
// trajectory.svg are written once, at the end, beside the target and renamed over it: a
// reader never finds half of one. begin() removes a summary.json or trajectory.svg left by
// an earlier run in the folder, so the files there always belong to one run.
#pragma once

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "sim/run_sink.h"

namespace formica::sim {

/// Writes text to path through path + ".tmp" and a rename. Returns false and sets error.
bool write_file_atomically(const std::string& path, const std::string& text, std::string& error);

/// The files of a run folder (docs/runs.md): run.json at begin() (atomically); trajectory.csv,
/// obstacles.csv, events.jsonl and inputs.jsonl as the run goes (each made at begin(), so
/// an empty inputs.jsonl says "no inputs"); summary.json at the end. The folder is made if
/// missing. begin() removes a summary.json or laser.jsonl left by an earlier run.
class RunFileSink : public RunSink {
 public:
  explicit RunFileSink(std::string dir);
  ~RunFileSink() override;  // flushes and closes what is open: a partial run stays readable
  RunFileSink(const RunFileSink&) = delete;
  RunFileSink& operator=(const RunFileSink&) = delete;

  void begin(const RunHeader& header) override;
  void row(const TrajectoryRow& row) override;
  void event(const RunEvent& event) override;
  void obstacle(const ObstacleRow& row) override;
  void input(const RunInput& input) override;
  void summary(const RunSummary& summary) override;
  void end() override;

  /// Empty, or the first thing that went wrong (a folder or file that cannot be written).
  /// After an error the sink writes nothing more.
  const std::string& error() const { return error_; }
  /// Writes what is waiting now rather than at the next flush point.
  void flush();

  static constexpr size_t kFlushBytes = 64 * 1024;

 private:
  struct File {
    std::FILE* f = nullptr;
    std::string pending;  // whole lines not yet written
  };
  bool open(File& file, const std::string& name);
  void write(File& file);
  void close(File& file);
  void fail(const std::string& what);

  std::string dir_;
  RunHeader header_;
  File csv_;
  File jsonl_;
  File obstacles_;
  File inputs_;
  Time next_flush_ = 0;
  std::string error_;
};

/// laser.jsonl (`formica run --record laser`): one line a recorded scan,
/// laser_jsonl_line(), ranges in whole millimetres. Of each robot's scans it keeps the
/// first and every `every`-th after it (kDefaultEvery: with the default 250 ms laser, a
/// scan every 2.5 s a robot, about 1.9 KB a line; a 64-robot, 10-minute run writes about
/// 15 000 lines, 29 MB, about the size of its trajectory.csv). Written in whole lines, as
/// trajectory.csv is.
class LaserFileSink : public RunSink {
 public:
  static constexpr int kDefaultEvery = 10;
  /// Throws std::invalid_argument if every < 1.
  explicit LaserFileSink(std::string path, int every = kDefaultEvery);
  ~LaserFileSink() override;
  LaserFileSink(const LaserFileSink&) = delete;
  LaserFileSink& operator=(const LaserFileSink&) = delete;

  void begin(const RunHeader& header) override;
  bool wants_scans() const override { return true; }
  void scan(const RobotScan& scan) override;
  void end() override;

  const std::string& error() const { return error_; }
  size_t lines() const { return lines_; }

 private:
  void write();

  std::string path_;
  int every_;
  RunHeader header_;
  std::vector<size_t> seen_;  // scans so far, per robot
  std::FILE* f_ = nullptr;
  std::string pending_;
  size_t lines_ = 0;
  std::string error_;
};

/// trajectory.svg (sim/trajectory_svg.cpp): the world from above in metres, with axes, tick
/// labels, a scale bar and a legend of every robot's name and colour; obstacles (as at
/// t = 0), every robot's path, the robot drawn every `every` seconds and where it ended;
/// and a marker where a formation switched (labelled with the new formation), a collision
/// (a red X), a fault or a sensor failure (a triangle) and a robot was killed (a black
/// square). Past 8 robots the robots are drawn less often, so that 64 stay readable.
///
/// It keeps only what the picture needs: the bounds, the markers (at most kMaxMarkers), and
/// per robot the path's points and the drawn poses. Up to kMaxPoints points a robot the
/// path has every row (the same picture as from the whole trajectory); beyond that it keeps
/// every second point and then takes every second row, and so on, so a soak of any length
/// holds at most kMaxPoints points and kMaxBodies drawn poses per robot (the drawn interval
/// doubles).
class TrajectorySvgSink : public RunSink {
 public:
  /// With a path, end() writes the picture there (atomically) and begin() removes an old one.
  explicit TrajectorySvgSink(std::string path = {}, double every = 5.0);

  void begin(const RunHeader& header) override;
  void row(const TrajectoryRow& row) override;
  void event(const RunEvent& event) override;
  void summary(const RunSummary& summary) override;
  void end() override;

  /// The picture of what has been seen so far.
  std::string svg() const;
  const std::string& error() const { return error_; }
  size_t points(int robot) const { return robots_.at(static_cast<size_t>(robot)).points.size(); }
  /// Pixels a metre in svg(): 40, or less for a world wider than kMaxPlotPixels / 40 m.
  double scale() const;

  static constexpr size_t kMaxPoints = 20000;
  static constexpr size_t kMaxBodies = 1000;
  static constexpr size_t kMaxMarkers = 2000;
  static constexpr double kMaxPlotPixels = 1000;

  /// What a marker marks, as the legend names it.
  enum class Mark { Switch, Collision, Fault, Killed };
  struct Marker {
    Mark mark = Mark::Switch;
    int robot = -1;  // whose position it is at; -1 when the event gave one
    double x = NAN;  // NaN until the robot's next row, for an event before its first
    double z = NAN;
    std::string label;
  };

 private:
  struct Point {
    double x = 0;
    double z = 0;
  };
  struct Track {
    std::vector<Point> points;
    std::vector<Pose> bodies;
    size_t stride = 1;  // keep one row in this many
    size_t seen = 0;    // rows so far; row n is kept when n % stride == 0
    Point last;         // the latest row, so the path ends where the robot is
    Pose last_pose;
    bool last_kept = false;
  };
  struct Bounds {
    double min_x = INFINITY, max_x = -INFINITY, min_z = INFINITY, max_z = -INFINITY;
    void grow(double x, double z, double r);
  };
  Bounds bounds() const;  // of the rows and the obstacles
  void keep_body(Track& track, const TrajectoryRow& row);
  int robot_index(const std::string& name) const;

  std::string path_;
  double every_;
  RunHeader header_;
  std::vector<Track> robots_;
  std::vector<Marker> markers_;
  size_t markers_left_out_ = 0;
  Bounds rows_;
  std::optional<double> ended_at_;  // s, from the summary
  bool stopped_early_ = false;
  std::string error_;
};

}  // namespace formica::sim
