#include "vehicle/app/sweep/sweep_plots.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/text/number_format.h"
#include "vehicle/app/sweep/robustness_report.h"
#include "vehicle/app/sweep/speed_range.h"
#include "vehicle/app/sweep/sweep_report.h"

namespace tunnelfly::app {
namespace {

using text::format_number;

constexpr double kWidth = 900, kPanelHeight = 210, kLeft = 70, kRight = 20, kTop = 30, kBottom = 40;

// The paper's Table I (straight tunnel, 10 flights a speed): 0 % up to 2.0 m/s.
const std::map<long, double> kPaperFailRate = {
    {2100, 0.1}, {2200, 0.3}, {2300, 0.4}, {2400, 0.3}, {2500, 0.6}};

long mm_per_s(double v) { return std::lround(v * 1000.0); }

std::string num(double v) { return format_number("%.1f", v); }

struct Box {
  double lo = 0, q1 = 0, median = 0, q3 = 0, hi = 0;
  bool empty = true;
};

// Whiskers at the furthest values within 1.5 IQR of the box (Tukey).
Box box_of(const std::vector<double>& v) {
  Box b;
  if (v.empty()) return b;
  b.empty = false;
  b.q1 = percentile(v, 25.0);
  b.median = percentile(v, 50.0);
  b.q3 = percentile(v, 75.0);
  const double reach = 1.5 * (b.q3 - b.q1);
  b.lo = b.q1;
  b.hi = b.q3;
  for (double x : v) {
    if (x >= b.q1 - reach) b.lo = std::min(b.lo, x);
    if (x <= b.q3 + reach) b.hi = std::max(b.hi, x);
  }
  return b;
}

// The smallest 1, 2 or 5 x 10^k at or above v (an axis maximum).
double nice_ceiling(double v) {
  if (!(v > 0.0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= v * (1.0 - 1e-12)) return m * p;
  }
  return 10.0 * p;
}

// Enough decimals for ticks at multiples of step (1.25 needs two, 2.5 one, 25 none).
const char* tick_format(double step) {
  if (std::fabs(step - std::round(step)) < 1e-9) return "%.0f";
  if (std::fabs(step * 10 - std::round(step * 10)) < 1e-9) return "%.1f";
  return "%.2f";
}

// Samples per speed (ascending) of one figure, for tunnel and open flights.
struct SpeedSeries {
  std::vector<double> speeds;
  std::vector<std::vector<double>> tunnel, open;
};

class Panel {
 public:
  Panel(std::ostringstream& svg, double top, std::size_t columns, double y_max)
      : svg_(svg), top_(top), columns_(columns), y_max_(nice_ceiling(y_max)) {}

  double x(double column) const {
    return kLeft + (column + 0.5) * (kWidth - kLeft - kRight) / static_cast<double>(columns_);
  }
  double column_width() const { return (kWidth - kLeft - kRight) / static_cast<double>(columns_); }
  double y(double value) const {
    return top_ + kPanelHeight - std::clamp(value / y_max_, 0.0, 1.0) * kPanelHeight;
  }

  void axes(const std::string& title, const std::string& unit, const std::vector<double>& speeds) {
    svg_ << "<g class=\"panel\"><text x=\"" << kLeft << "\" y=\"" << num(top_ - 8)
         << "\" class=\"title\">" << title << "</text>\n";
    for (int t = 0; t <= 4; ++t) {
      const double v = y_max_ * t / 4.0;
      svg_ << "<line x1=\"" << kLeft << "\" x2=\"" << kWidth - kRight << "\" y1=\"" << num(y(v))
           << "\" y2=\"" << num(y(v)) << "\" class=\"grid\"/><text x=\"" << kLeft - 6 << "\" y=\""
           << num(y(v) + 4) << "\" class=\"tick\" text-anchor=\"end\">"
           << format_number(tick_format(y_max_ / 4.0), v) << "</text>\n";
    }
    for (std::size_t i = 0; i < speeds.size(); ++i) {
      svg_ << "<text x=\"" << num(x(i)) << "\" y=\"" << num(top_ + kPanelHeight + 14)
           << "\" class=\"tick\" text-anchor=\"middle\">" << format_number("%.1f", speeds[i])
           << "</text>\n";
    }
    svg_ << "<text x=\"12\" y=\"" << num(top_ + kPanelHeight / 2) << "\" class=\"unit\">" << unit
         << "</text></g>\n";
  }

  void box(double column, double offset, const Box& b, const char* cls) {
    if (b.empty) return;
    const double w = column_width() * 0.3, cx = x(column) + offset * column_width();
    svg_ << "<g class=\"box " << cls << "\"><line x1=\"" << num(cx) << "\" x2=\"" << num(cx)
         << "\" y1=\"" << num(y(b.lo)) << "\" y2=\"" << num(y(b.hi)) << "\"/><rect x=\""
         << num(cx - w / 2) << "\" y=\"" << num(y(b.q3)) << "\" width=\"" << num(w)
         << "\" height=\"" << num(std::max(0.5, y(b.q1) - y(b.q3))) << "\"/><line x1=\""
         << num(cx - w / 2) << "\" x2=\"" << num(cx + w / 2) << "\" y1=\"" << num(y(b.median))
         << "\" y2=\"" << num(y(b.median)) << "\" class=\"median\"/></g>\n";
  }

  void line(const std::vector<double>& values, const char* cls) {
    svg_ << "<polyline class=\"" << cls << "\" points=\"";
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (std::isfinite(values[i])) svg_ << num(x(i)) << ',' << num(y(values[i])) << ' ';
    }
    svg_ << "\"/>\n";
  }

  void frame(std::size_t first, std::size_t last) {
    const double x0 = x(first) - column_width() / 2, x1 = x(last) + column_width() / 2;
    svg_ << "<rect class=\"selected\" x=\"" << num(x0) << "\" y=\"" << num(top_) << "\" width=\""
         << num(x1 - x0) << "\" height=\"" << num(kPanelHeight) << "\"/>\n";
  }

 private:
  std::ostringstream& svg_;
  double top_;
  std::size_t columns_;
  double y_max_;
};

const char* kStyle =
    "<style>text{font:12px sans-serif}.title{font-weight:bold}.grid{stroke:#ddd}"
    ".box line,.box rect{stroke:#333;stroke-width:1}.box.tunnel rect{fill:#9ecae1}"
    ".box.open rect{fill:#fdd0a2}.box .median{stroke:#000;stroke-width:2}"
    ".diff{fill:none;stroke:#2ca02c;stroke-width:2}.selected{fill:none;stroke:#ff7f0e;"
    "stroke-width:3}.bar{fill:#e6550d}.paper{fill:#000}</style>\n";

std::string svg_open(double height) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(kWidth) + "\" height=\"" +
         num(height) + "\" viewBox=\"0 0 " + num(kWidth) + " " + num(height) + "\">\n" + kStyle;
}

struct Figures {
  std::vector<SpeedSummary> rows;
  std::vector<double> features_p10;
  std::map<long, std::vector<double>> features;  // per speed [mm/s]
  SpeedSeries lon, lat, ver;
  SpeedRange range;
};

Figures gather(const std::vector<SweepFlight>& flights, const std::string& tunnel_world,
               const std::string& open_world) {
  Figures fig;
  const auto is_open = [&](const SweepFlight& f) {
    return !open_world.empty() && f.world == open_world;
  };
  fig.rows =
      open_world.empty() ? summarise_all(flights) : summarise(flights, tunnel_world, open_world);
  std::map<long, std::size_t> column;
  for (const SpeedSummary& r : fig.rows) {
    column[mm_per_s(r.speed_mps)] = fig.lon.speeds.size();
    for (SpeedSeries* s : {&fig.lon, &fig.lat, &fig.ver}) {
      s->speeds.push_back(r.speed_mps);
      s->tunnel.emplace_back();
      s->open.emplace_back();
    }
  }
  for (const SweepFlight& f : flights) {
    const auto it = column.find(mm_per_s(f.speed_mps));
    if (it == column.end() || (!is_open(f) && !open_world.empty() && f.world != tunnel_world)) {
      continue;
    }
    const bool open = is_open(f);
    const RmseSummary& e = f.result.rmse;
    if (!std::isfinite(e.longitudinal)) continue;  // an "error" row has no figures
    (open ? fig.lon.open : fig.lon.tunnel)[it->second].push_back(100.0 * e.longitudinal);
    (open ? fig.lat.open : fig.lat.tunnel)[it->second].push_back(100.0 * e.lateral);
    (open ? fig.ver.open : fig.ver.tunnel)[it->second].push_back(100.0 * e.vertical);
    if (!open && f.mission.min_tracked_features >= 0) {
      fig.features[mm_per_s(f.speed_mps)].push_back(f.mission.min_tracked_features);
    }
  }
  for (const SpeedSummary& r : fig.rows) {
    const auto it = fig.features.find(mm_per_s(r.speed_mps));
    fig.features_p10.push_back(it == fig.features.end() ? NAN : percentile(it->second, 10.0));
  }
  fig.range = select_speed_range(fig.rows, fig.features_p10);
  return fig;
}

double series_max(const SpeedSeries& s) {
  double m = 0.0;
  for (const auto* side : {&s.tunnel, &s.open})
    for (const auto& v : *side)
      for (double x : v) m = std::max(m, x);
  return m;
}

void frame_range(Panel& p, const std::vector<double>& speeds, const SpeedRange& range) {
  std::size_t first = speeds.size(), last = 0;
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    if (speeds[i] >= range.low_mps - 1e-9 && speeds[i] <= range.high_mps + 1e-9) {
      first = std::min(first, i);
      last = i;
    }
  }
  if (first < speeds.size()) p.frame(first, last);
}

void rmse_panel(std::ostringstream& svg, double top, const SpeedSeries& s, const char* axis,
                const Figures& fig) {
  Panel p(svg, top, s.speeds.size(), series_max(s));
  p.axes(std::string(axis) + " RMSE (blue: tunnel, orange: open air, green: tunnel - open medians)",
         "cm", s.speeds);
  std::vector<double> diff;
  for (std::size_t i = 0; i < s.speeds.size(); ++i) {
    const bool has_open = !s.open[i].empty();
    p.box(static_cast<double>(i), has_open ? -0.18 : 0.0, box_of(s.tunnel[i]), "tunnel");
    if (has_open) p.box(static_cast<double>(i), 0.18, box_of(s.open[i]), "open");
    const double t = s.tunnel[i].empty() ? NAN : percentile(s.tunnel[i], 50.0);
    diff.push_back(has_open ? t - percentile(s.open[i], 50.0) : NAN);
  }
  p.line(diff, "diff");
  if (fig.range.found) frame_range(p, s.speeds, fig.range);
}

void features_panel(std::ostringstream& svg, double top, const Figures& fig) {
  const std::vector<double>& speeds = fig.lon.speeds;
  double most = 0.0;
  for (const auto& [v, counts] : fig.features)
    for (double c : counts) most = std::max(most, c);
  Panel p(svg, top, speeds.size(), most);
  p.axes("minimum tracked features in the tunnel", "count", speeds);
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    const auto it = fig.features.find(mm_per_s(speeds[i]));
    if (it != fig.features.end()) p.box(static_cast<double>(i), 0.0, box_of(it->second), "tunnel");
  }
  if (fig.range.found) frame_range(p, speeds, fig.range);
}

std::string rmse_svg(const Figures& fig) {
  const bool features = !fig.features.empty();
  const double step = kPanelHeight + kTop + kBottom;
  std::ostringstream svg;
  svg << svg_open(step * (features ? 4 : 3));
  rmse_panel(svg, kTop, fig.lon, "longitudinal", fig);
  rmse_panel(svg, kTop + step, fig.lat, "lateral", fig);
  rmse_panel(svg, kTop + 2 * step, fig.ver, "vertical", fig);
  if (features) features_panel(svg, kTop + 3 * step, fig);
  svg << "</svg>\n";
  return svg.str();
}

std::string fail_rate_svg(const Figures& fig) {
  const std::vector<double>& speeds = fig.lon.speeds;
  std::ostringstream svg;
  svg << svg_open(kPanelHeight + kTop + kBottom);
  Panel p(svg, kTop, speeds.size(), 100.0);
  p.axes(
      "fail rate in the tunnel (bars: this sweep; black dots: the paper's Table I, straight "
      "tunnel)",
      "%", speeds);
  for (std::size_t i = 0; i < fig.rows.size(); ++i) {
    const double rate = 100.0 * fig.rows[i].fail_rate(), w = p.column_width() * 0.6;
    svg << "<rect class=\"bar\" x=\"" << num(p.x(i) - w / 2) << "\" y=\"" << num(p.y(rate))
        << "\" width=\"" << num(w) << "\" height=\"" << num(p.y(0) - p.y(rate)) << "\"><title>"
        << format_number("%.1f", speeds[i]) << " m/s: " << fig.rows[i].failures << " of "
        << fig.rows[i].flights << "</title></rect>\n";
    const long key = mm_per_s(speeds[i]);
    if (key >= 100 && key <= 2500) {
      const auto it = kPaperFailRate.find(key);
      const double paper = it == kPaperFailRate.end() ? 0.0 : 100.0 * it->second;
      svg << "<circle class=\"paper\" cx=\"" << num(p.x(i)) << "\" cy=\"" << num(p.y(paper))
          << "\" r=\"4\"/>\n";
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string cm(double m) { return format_number("%.1f", 100.0 * m); }

std::string speed_table(const Figures& fig) {
  std::ostringstream t;
  t << "<table><tr><th>speed m/s</th><th>flights</th><th>fail %</th><th>lat RMSE cm</th>"
       "<th>ver RMSE cm</th><th>lat - open cm</th><th>ver - open cm</th><th>min features p10"
       "</th></tr>\n";
  for (std::size_t i = 0; i < fig.rows.size(); ++i) {
    const SpeedSummary& r = fig.rows[i];
    const AxisFigures& tu = r.tunnel_median_rmse;
    // Without open-air flights there is no difference to show.
    const auto minus_open = [&](double AxisFigures::*axis) {
      return r.open_median_rmse ? cm(tu.*axis - (*r.open_median_rmse).*axis) : std::string("-");
    };
    t << "<tr><td>" << format_number("%.1f", r.speed_mps) << "</td><td>" << r.flights << "</td><td>"
      << format_number("%.0f", 100.0 * r.fail_rate()) << "</td><td>" << cm(tu.lateral)
      << "</td><td>" << cm(tu.vertical) << "</td><td>" << minus_open(&AxisFigures::lateral)
      << "</td><td>" << minus_open(&AxisFigures::vertical) << "</td><td>"
      << (std::isnan(fig.features_p10[i]) ? "-" : format_number("%.0f", fig.features_p10[i]))
      << "</td></tr>\n";
  }
  t << "</table>\n";
  return t.str();
}

std::string index_html(const Figures& fig, const std::string& rmse, const std::string& fail) {
  std::ostringstream h;
  h << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>tunnelfly speed sweep</title>"
       "<style>body{font-family:sans-serif;margin:2em;max-width:960px}table{border-collapse:"
       "collapse}td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}</style></head>"
       "<body>\n<h1>Speed sweep</h1>\n<p id=\"range\">Recommended range: "
    << (fig.range.found ? format_number("%.1f", fig.range.low_mps) + " - " +
                              format_number("%.1f", fig.range.high_mps) + " m/s"
                        : std::string("none (no speed meets the rule)"))
    << "</p>\n<p id=\"rule\">Rule: " << describe(SpeedRangeRule{}) << ".</p>\n"
    << "<h2>RMSE per axis and speed (Fig. 5)</h2>\n<figure id=\"rmse\">" << rmse
    << "</figure>\n<h2>Fail rate (Table I)</h2>\n<figure id=\"fail\">" << fail << "</figure>\n"
    << "<h2>Per speed</h2>\n"
    << speed_table(fig) << "</body></html>\n";
  return h.str();
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!(out << text)) throw std::runtime_error("cannot write '" + path.string() + "'");
}

}  // namespace

void write_sweep_plots(const std::string& dir, const std::vector<SweepFlight>& flights,
                       const std::string& tunnel_world, const std::string& open_world) {
  const Figures fig = gather(flights, tunnel_world, open_world);
  if (fig.rows.empty()) return;
  std::filesystem::create_directories(dir);
  const std::string rmse = rmse_svg(fig), fail = fail_rate_svg(fig);
  write_text(std::filesystem::path(dir) / "rmse_by_speed.svg", rmse);
  write_text(std::filesystem::path(dir) / "fail_rate.svg", fail);
  write_text(std::filesystem::path(dir) / "index.html", index_html(fig, rmse, fail));
}

}  // namespace tunnelfly::app
