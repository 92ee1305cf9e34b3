// trajectory.svg: the picture of a run (docs/runs.md, "The picture").
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/core/xml.h"
#include "sim/run_files.h"

namespace formica::sim {

namespace {

// Pixels a metre for a world that fits; a bigger one is shrunk to kMaxPlotPixels.
constexpr double kPixelsPerMetre = 40;
// Around the plot: tick labels and the axis title on the left, the title above, the tick
// labels, the axis title and the key of the markers below.
constexpr double kLeft = 58;
constexpr double kTop = 30;
constexpr double kBelow = 64;
constexpr double kLegendGap = 18;
constexpr double kLegendRow = 16;
// Up to this many robots each is drawn every `every` seconds; more thin out.
constexpr size_t kRobotsDrawnInFull = 8;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

// 1, 2 or 5 times a power of ten, at least `raw`.
double nice_step(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw * (1 - 1e-9)) return m * power;
  }
  return 10 * power;
}

std::string metres(double v) {
  if (std::abs(v) < 1e-9) v = 0;  // no "-0"
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// The plot's coordinates: world X-Z seen from above, +Z up the page and +X to the left, as
// a robot facing +Z sees it (headings turn from +Z towards +X, counter-clockwise).
struct Frame {
  double min_x, max_x, min_z, max_z, scale;
  double px(double x) const { return (max_x - x) * scale; }
  double pz(double z) const { return (max_z - z) * scale; }
  double width() const { return (max_x - min_x) * scale; }
  double height() const { return (max_z - min_z) * scale; }
  // Sizes that follow the picture: thin paths and small marks in a big world.
  double stroke() const { return std::clamp(0.04 * scale, 0.8, 2.0); }
  double mark() const { return std::clamp(0.15 * scale, 3.0, 6.0); }
};

// Grid lines and tick labels every nice step (one about every 70 px), the frame and the
// axis titles; in the plot's coordinates.
std::string axes(const Frame& f) {
  const double step = nice_step(70 / f.scale);
  std::string s = "<g class=\"axes\" stroke=\"#ddd\" stroke-width=\"1\">\n";
  std::string labels = "<g class=\"ticks\" font-size=\"11\" fill=\"#444\">\n";
  for (double x = std::ceil(f.min_x / step) * step; x <= f.max_x; x += step) {
    s += "<line x1=\"" + num(f.px(x)) + "\" y1=\"0\" x2=\"" + num(f.px(x)) + "\" y2=\"" +
         num(f.height()) + "\"/>\n";
    labels += "<text class=\"tick\" x=\"" + num(f.px(x)) + "\" y=\"" + num(f.height() + 14) +
              "\" text-anchor=\"middle\">" + metres(x) + "</text>\n";
  }
  for (double z = std::ceil(f.min_z / step) * step; z <= f.max_z; z += step) {
    s += "<line x1=\"0\" y1=\"" + num(f.pz(z)) + "\" x2=\"" + num(f.width()) + "\" y2=\"" +
         num(f.pz(z)) + "\"/>\n";
    labels += "<text class=\"tick\" x=\"-5\" y=\"" + num(f.pz(z) + 4) + "\" text-anchor=\"end\">" +
              metres(z) + "</text>\n";
  }
  s += "</g>\n<rect fill=\"none\" stroke=\"#999\" width=\"" + num(f.width()) + "\" height=\"" +
       num(f.height()) + "\"/>\n";
  // Centred under a plot wide enough for it, else from its left edge.
  const bool wide = f.width() > 200;
  labels += "<text x=\"" + num(wide ? f.width() / 2 : 0) + "\" y=\"" + num(f.height() + 30) +
            "\" text-anchor=\"" + (wide ? "middle" : "start") + "\">x (m), +x to the left</text>\n";
  labels += "<text transform=\"translate(-44 " + num(f.height() / 2) +
            ") rotate(-90)\" text-anchor=\"middle\">z (m)</text>\n</g>\n";
  return s + labels;
}

// A bar of a round length, about a seventh of the plot wide (at least 1 m and 20 px),
// starting at (left, y), its length written after it.
std::string scale_bar(const Frame& f, double left, double y) {
  const double length = nice_step(std::max(f.width() / 7, 20.0) / f.scale);
  const double w = length * f.scale;
  return "<g class=\"scale-bar\"><path fill=\"none\" stroke=\"#000\" stroke-width=\"2\" d=\"M" +
         num(left) + " " + num(y - 8) + " v6 h" + num(w) + " v-6\"/><text x=\"" +
         num(left + w + 5) + "\" y=\"" + num(y) + "\">" + metres(length) + " m</text></g>\n";
}

// The width the key of the markers takes (marker_key below).
constexpr double kKeyWidth = 560;

std::string obstacles(const Frame& f, const std::vector<ObstacleDef>& defs) {
  std::string s;
  for (const auto& d : defs) {
    if (d.shape == ObstacleShape::Cylinder) {
      s += "<circle cx=\"" + num(f.px(d.pose.x)) + "\" cy=\"" + num(f.pz(d.pose.z)) + "\" r=\"" +
           num(d.radius * f.scale) + "\" fill=\"#888\"/>\n";
    } else {
      // A box's length runs along its heading: rotate the rectangle by the heading.
      const double deg = d.pose.heading * 180 / M_PI;
      s += "<rect x=\"" + num(f.px(d.pose.x) - d.width * f.scale / 2) + "\" y=\"" +
           num(f.pz(d.pose.z) - d.length * f.scale / 2) + "\" width=\"" + num(d.width * f.scale) +
           "\" height=\"" + num(d.length * f.scale) + "\" fill=\"#888\" transform=\"rotate(" +
           num(-deg) + " " + num(f.px(d.pose.x)) + " " + num(f.pz(d.pose.z)) + ")\"/>\n";
    }
  }
  return s;
}

// The chassis outline at a pose: see-through on the way, solid where the robot ended.
std::string body(const Frame& f, const Pose& b, const std::string& colour, bool last) {
  const double deg = b.heading * 180 / M_PI;
  return "<rect x=\"" + num(f.px(b.x) - 0.19 * f.scale) + "\" y=\"" +
         num(f.pz(b.z) - 0.23 * f.scale) + "\" width=\"" + num(0.38 * f.scale) + "\" height=\"" +
         num(0.455 * f.scale) + "\" fill=\"" + colour +
         (last ? "\" stroke=\"#222\" stroke-width=\"0.8\""
               : "\" fill-opacity=\"0.5\" stroke=\"" + colour + "\"") +
         " transform=\"rotate(" + num(-deg) + " " + num(f.px(b.x)) + " " + num(f.pz(b.z)) +
         ")\"/>\n";
}

using Mark = TrajectorySvgSink::Mark;

const char* mark_class(Mark m) {
  switch (m) {
    case Mark::Switch:
      return "mark-switch";
    case Mark::Collision:
      return "mark-collision";
    case Mark::Fault:
      return "mark-fault";
    case Mark::Killed:
      return "mark-killed";
  }
  return "";
}

// One marker's shape, centred on (x, y), r its half size.
std::string mark_shape(Mark m, double x, double y, double r, const std::string& cls) {
  const std::string c = cls.empty() ? "" : " class=\"" + cls + "\"";
  switch (m) {
    case Mark::Switch:
      return "<path" + c + " fill=\"#ffd54a\" stroke=\"#222\" stroke-width=\"0.8\" d=\"M" + num(x) +
             " " + num(y - r) + " l" + num(r) + " " + num(r) + " l" + num(-r) + " " + num(r) +
             " l" + num(-r) + " " + num(-r) + "z\"/>";
    case Mark::Collision:
      return "<path" + c + " fill=\"none\" stroke=\"#e00\" stroke-width=\"2\" d=\"M" + num(x - r) +
             " " + num(y - r) + " L" + num(x + r) + " " + num(y + r) + " M" + num(x - r) + " " +
             num(y + r) + " L" + num(x + r) + " " + num(y - r) + "\"/>";
    case Mark::Fault:
      return "<path" + c + " fill=\"#ff8c00\" stroke=\"#222\" stroke-width=\"0.8\" d=\"M" + num(x) +
             " " + num(y - r) + " L" + num(x + r) + " " + num(y + r) + " L" + num(x - r) + " " +
             num(y + r) + "z\"/>";
    case Mark::Killed:
      return "<rect" + c + " fill=\"#111\" x=\"" + num(x - r) + "\" y=\"" + num(y - r) +
             "\" width=\"" + num(2 * r) + "\" height=\"" + num(2 * r) + "\"/>";
  }
  return "";
}

// Labels placed so far, so that the next one does not land on them.
struct LabelSpace {
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> boxes;
  // Where a label `text` beside (x, y) overlaps no other, or false.
  bool place(double x, double y, double r, const std::string& text, double& lx, double& ly) {
    const double w = 6.0 * static_cast<double>(text.size()) + 2, h = 11;
    for (auto [dx, dy] : {std::pair{1, -1}, {1, 1}, {-1, -1}, {-1, 1}}) {
      Box b{dx > 0 ? x + r + 1 : x - r - 1 - w, dy < 0 ? y - r - h : y + r, 0, 0};
      b.x1 = b.x0 + w;
      b.y1 = b.y0 + h;
      bool free = std::none_of(boxes.begin(), boxes.end(), [&](const Box& o) {
        return b.x0 < o.x1 && o.x0 < b.x1 && b.y0 < o.y1 && o.y0 < b.y1;
      });
      if (free) {
        boxes.push_back(b);
        lx = b.x0 + 1;
        ly = b.y1 - 2;
        return true;
      }
    }
    return false;
  }
};

std::string markers(const Frame& f, const std::vector<TrajectorySvgSink::Marker>& list) {
  std::string s = "<g class=\"markers\" font-size=\"10\">\n";
  std::string labels;
  LabelSpace space;
  const double r = f.mark();
  for (const auto& m : list) {
    if (std::isnan(m.x)) continue;  // a robot that never had a row
    const double x = f.px(m.x), y = f.pz(m.z);
    s += mark_shape(m.mark, x, y, r, mark_class(m.mark)) + "\n";
    double lx = 0, ly = 0;
    if (!m.label.empty() && space.place(x, y, r, m.label, lx, ly)) {
      labels +=
          "<text x=\"" + num(lx) + "\" y=\"" + num(ly) + "\">" + xml_escaped(m.label) + "</text>\n";
    }
  }
  return s + labels + "</g>\n";
}

// What the markers mean, in a row starting at (x, y).
std::string marker_key(double x, double y) {
  std::string s = "<g class=\"key\" font-size=\"11\">\n";
  for (auto [m, what] : {std::pair{Mark::Switch, "formation switch (new formation)"},
                         {Mark::Collision, "collision"},
                         {Mark::Fault, "fault, sensor failure"},
                         {Mark::Killed, "robot killed"}}) {
    s += mark_shape(m, x + 5, y - 4, 5, "") + "<text x=\"" + num(x + 14) + "\" y=\"" + num(y) +
         "\">" + what + "</text>\n";
    x += 22 + 6.2 * static_cast<double>(std::string(what).size());
  }
  return s + "</g>\n";
}

// Every robot's name in its colour, in columns as high as the plot (at least 8 rows).
struct Legend {
  size_t rows = 1;
  double column_width = 0;
  size_t columns = 0;
  double width() const { return column_width * static_cast<double>(columns); }
  double height() const { return kLegendRow * static_cast<double>(rows) + 18; }
};

Legend legend_layout(const std::vector<RunRobot>& robots, double plot_height) {
  Legend l;
  l.rows = std::max<size_t>(8, static_cast<size_t>(plot_height / kLegendRow) - 1);
  l.rows = std::min(l.rows, std::max<size_t>(1, robots.size()));
  size_t longest = 6;
  for (const auto& r : robots) longest = std::max(longest, r.name.size());
  l.column_width = 34 + 6.5 * static_cast<double>(longest);
  l.columns = (robots.size() + l.rows - 1) / l.rows;
  return l;
}

std::string legend(const std::vector<RunRobot>& robots, const Legend& l, double x, double y) {
  std::string s = "<g class=\"legend\" font-size=\"11\">\n<text x=\"" + num(x) + "\" y=\"" +
                  num(y + 10) + "\" font-weight=\"bold\">robots</text>\n";
  for (size_t i = 0; i < robots.size(); ++i) {
    const double cx = x + l.column_width * static_cast<double>(i / l.rows);
    const double cy = y + 18 + kLegendRow * static_cast<double>(i % l.rows) + 8;
    const std::string colour = xml_escaped(robots[i].colour);
    s += "<line x1=\"" + num(cx) + "\" y1=\"" + num(cy - 4) + "\" x2=\"" + num(cx + 20) +
         "\" y2=\"" + num(cy - 4) + "\" stroke=\"" + colour + "\" stroke-width=\"4\"/><text " +
         "class=\"legend-entry\" x=\"" + num(cx + 26) + "\" y=\"" + num(cy) + "\">" +
         xml_escaped(robots[i].name) + "</text>\n";
  }
  return s + "</g>\n";
}

}  // namespace

TrajectorySvgSink::TrajectorySvgSink(std::string path, double every)
    : path_(std::move(path)), every_(every) {}

void TrajectorySvgSink::Bounds::grow(double x, double z, double r) {
  min_x = std::min(min_x, x - r);
  max_x = std::max(max_x, x + r);
  min_z = std::min(min_z, z - r);
  max_z = std::max(max_z, z + r);
}

void TrajectorySvgSink::begin(const RunHeader& header) {
  header_ = header;
  robots_.assign(header.robots.size(), Track{});
  if (!path_.empty()) {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
}

void TrajectorySvgSink::row(const TrajectoryRow& row) {
  rows_.grow(row.pose.x, row.pose.z, 0.5);
  Track& track = robots_.at(static_cast<size_t>(row.robot));
  if (track.seen == 0) {
    // Markers of events before the robot's first row stand where it starts.
    for (Marker& m : markers_) {
      if (m.robot == row.robot && std::isnan(m.x)) m.x = row.pose.x, m.z = row.pose.z;
    }
  }
  track.last = {row.pose.x, row.pose.z};
  track.last_pose = row.pose;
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
  keep_body(track, row);
}

void TrajectorySvgSink::keep_body(Track& track, const TrajectoryRow& row) {
  // Robot k is drawn at the first row at or after k * every.
  if (row.t < static_cast<Time>(track.bodies.size()) * from_seconds(every_)) return;
  track.bodies.push_back(row.pose);
  if (track.bodies.size() <= kMaxBodies) return;
  every_ *= 2;
  for (Track& t : robots_) {
    size_t kept = 0;
    for (size_t i = 0; i < t.bodies.size(); i += 2) t.bodies[kept++] = t.bodies[i];
    t.bodies.resize(kept);
  }
}

int TrajectorySvgSink::robot_index(const std::string& name) const {
  for (size_t i = 0; i < header_.robots.size(); ++i) {
    if (header_.robots[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void TrajectorySvgSink::event(const RunEvent& event) {
  const std::string kind = event.kind();
  const std::string what = event.json.value("event", "");
  Marker m;
  if (kind == "formation") {
    m.mark = Mark::Switch;
    m.label = event.json.value("formation", "");
  } else if (kind == "collision") {
    m.mark = Mark::Collision;
    m.x = event.json.value("x", NAN);
    m.z = event.json.value("z", NAN);
  } else if (kind == "fault" || kind == "drive_fault") {
    m.mark = Mark::Fault;
    m.label = event.json.value(kind == "fault" ? "code" : "fault", "");
  } else if (kind == "world" && (what == "laser_fail" || what == "gps_dropout_start")) {
    m.mark = Mark::Fault;
    m.label = what;
  } else if (kind == "robot_killed") {
    m.mark = Mark::Killed;
    m.label = "killed";
  } else {
    return;
  }
  if (markers_.size() >= kMaxMarkers) {
    ++markers_left_out_;
    return;
  }
  if (std::isnan(m.x)) {
    const std::string robot =
        kind == "world" ? event.json.value("target", "") : event.json.value("robot", "");
    m.robot = robot_index(robot);
    if (m.robot >= 0 && robots_[static_cast<size_t>(m.robot)].seen > 0) {
      const Point& at = robots_[static_cast<size_t>(m.robot)].last;
      m.x = at.x;
      m.z = at.z;
    }
  }
  markers_.push_back(std::move(m));
}

void TrajectorySvgSink::summary(const RunSummary& summary) {
  ended_at_ = summary.duration;
  stopped_early_ = summary.stopped_early;
}

void TrajectorySvgSink::end() {
  if (path_.empty()) return;
  write_file_atomically(path_, svg(), error_);
}

TrajectorySvgSink::Bounds TrajectorySvgSink::bounds() const {
  Bounds b = rows_;
  if (!std::isfinite(b.min_x)) return b;  // no rows: nothing to draw
  for (const auto& d : header_.obstacles) {
    if (d.shape != ObstacleShape::Box) {
      b.grow(d.pose.x, d.pose.z, d.radius);
      continue;
    }
    // The turned box's own extent along x and z: its length runs along its heading.
    const double c = std::abs(std::cos(d.pose.heading)), s = std::abs(std::sin(d.pose.heading));
    const double rx = 0.5 * (d.width * c + d.length * s), rz = 0.5 * (d.length * c + d.width * s);
    b.min_x = std::min(b.min_x, d.pose.x - rx);
    b.max_x = std::max(b.max_x, d.pose.x + rx);
    b.min_z = std::min(b.min_z, d.pose.z - rz);
    b.max_z = std::max(b.max_z, d.pose.z + rz);
  }
  return b;
}

double TrajectorySvgSink::scale() const {
  const Bounds b = bounds();
  const double extent = std::max(b.max_x - b.min_x, b.max_z - b.min_z);
  if (!std::isfinite(extent) || extent * kPixelsPerMetre <= kMaxPlotPixels) {
    return kPixelsPerMetre;
  }
  return kMaxPlotPixels / extent;
}

std::string TrajectorySvgSink::svg() const {
  const Bounds b = bounds();
  if (!std::isfinite(b.min_x)) return "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n";
  const Frame f{b.min_x, b.max_x, b.min_z, b.max_z, scale()};
  const Legend l = legend_layout(header_.robots, f.height());
  const double width = std::max(kLeft + f.width() + kLegendGap + l.width() + 8,
                                kLeft + kKeyWidth + 10 + 2.5 * std::max(f.width() / 7, 20.0) + 40);
  const double height = kTop + std::max(f.height() + kBelow, l.height()) + 8;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) +
                    "\" height=\"" + num(height) + "\" viewBox=\"0 0 " + num(width) + " " +
                    num(height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
  const bool one = header_.robots.size() == 1;
  std::string title = xml_escaped(header_.scenario) + ": " + std::to_string(header_.robots.size()) +
                      (one ? " robot" : " robots");
  if (ended_at_) {
    title += ", " + metres(std::round(*ended_at_ * 10) / 10) + " s" +
             (stopped_early_ ? " (stopped early)" : "");
  }
  const size_t thin = (header_.robots.size() + kRobotsDrawnInFull - 1) / kRobotsDrawnInFull;
  title += std::string(one ? "; the robot" : "; robots") + " drawn every " +
           metres(every_ * static_cast<double>(std::max<size_t>(1, thin))) +
           (one ? " s and where it ended" : " s and where they ended");
  if (markers_left_out_ > 0) title += "; " + std::to_string(markers_left_out_) + " marks left out";
  svg += "<text class=\"title\" x=\"" + num(kLeft) + "\" y=\"18\" font-size=\"13\">" + title +
         "</text>\n";
  svg += "<g transform=\"translate(" + num(kLeft) + " " + num(kTop) + ")\">\n";
  svg += "<rect width=\"" + num(f.width()) + "\" height=\"" + num(f.height()) +
         "\" fill=\"#f7f7f2\"/>\n";
  svg += axes(f) + obstacles(f, header_.obstacles);
  for (size_t i = 0; i < robots_.size(); ++i) {
    const Track& track = robots_[i];
    const std::string colour = xml_escaped(header_.robots[i].colour);
    std::string points;
    for (const Point& p : track.points) points += num(f.px(p.x)) + "," + num(f.pz(p.z)) + " ";
    if (track.seen > 0 && !track.last_kept) {
      points += num(f.px(track.last.x)) + "," + num(f.pz(track.last.z)) + " ";
    }
    svg += "<polyline points=\"" + points + "\" fill=\"none\" stroke=\"" + colour +
           "\" stroke-width=\"" + num(f.stroke()) + "\"/>\n";
    for (size_t k = 0; k < track.bodies.size(); k += std::max<size_t>(1, thin)) {
      svg += body(f, track.bodies[k], colour, false);
    }
    if (track.seen > 0) svg += body(f, track.last_pose, colour, true);
  }
  svg += markers(f, markers_);
  svg += marker_key(0, f.height() + 52);
  svg += scale_bar(f, kKeyWidth + 10, f.height() + 52);
  svg += "</g>\n";
  svg += legend(header_.robots, l, kLeft + f.width() + kLegendGap, kTop);
  return svg + "</svg>\n";
}

}  // namespace formica::sim
