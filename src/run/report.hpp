// What a run shows: output columns named after the model's symbols, CSV, hand-written SVG plots,
// a progress bar on a terminal.
#pragma once
#include <chrono>
#include <string>
#include <vector>

#include "run/integrate.hpp"

namespace maggi::run {

// The m constraint residuals at a state: a^k q' + a^k_{n+1} for rows given in velocity form, f_k(q,t)
// for those given at position level (holonomic_rows); work holds n_holonomic values.
template <class S>
void constraint_residuals(const Problem& pb, S t, const S* x, const S* p, const S* u, S* r, S* work);
// T + V.
template <class S> S energy(const Problem& pb, S t, const S* x, const S* p, const S* u);

// Table of outputs on the grid: t, the states, the reactions (reaction_names), energy (T + V), the
// residuals (above) named residual_NAME after lambda_NAME (residual_1..m for unnamed rows).
struct Columns {
  std::vector<std::string> names;
  std::vector<double> values;  // (rows x names.size()), row-major
  std::size_t rows() const { return names.empty() ? 0 : values.size() / names.size(); }
  double at(std::size_t r, std::size_t c) const { return values[r * names.size() + c]; }
};

Columns output_columns(const Problem& pb, const Trajectory<double>& tr, const Outputs& what);

// Energy T + V along a trajectory (any precision); NaN where the header has no energy kernels
// (specialized to a scene without energy).
template <class S> std::vector<double> energies(const Problem& pb, const Trajectory<S>& tr);

// The largest constraint residuals along a trajectory, by level: position = max |f_k(q,t)| over
// the holonomic rows, velocity = max |a^k q' + a^k_t| over every row (holonomic rows in their
// velocity form too). In the maggi/hadamard layouts q' = kinematics(x) satisfies the velocity rows
// by construction, so there `velocity` is rounding; in the null space both levels drift.
struct ResidualMaxima {
  double position = 0, velocity = 0;
  double largest() const { return position > velocity ? position : velocity; }
};
template <class S> ResidualMaxima residual_maxima(const Problem& pb, const Trajectory<S>& tr);
// residual_maxima(...).largest()
template <class S> double max_residual(const Problem& pb, const Trajectory<S>& tr);

// The texts the writers below write (write_all_atomically puts several outputs down together).
// `comments`: lines written first, each prefixed "# " (what produced the table, e.g. the formulation).
std::string csv_text(const Columns& c, const std::vector<std::string>& comments = {});
std::string time_plot_svg(const Columns& c, const std::string& title);
bool write_csv(const std::string& path, const Columns& c, const std::vector<std::string>& comments = {});
// One panel per column (t excluded) against t, labelled with its name: energy as the relative drift
// (E - E0)/|E0|, residuals as magnitudes on a log scale; above them the x-y path when the columns
// include x and y (a planar position).
bool write_time_plot(const std::string& path, const Columns& c, const std::string& title);

struct Series {
  std::string label;
  std::vector<double> x, y;  // plotted as log10
  bool dashed = false;        // a bound drawn beside a measured line (no marks, no legend entry)
  // optional, beside x: the spread of each point's x (the repeats' fastest and slowest run),
  // drawn as a horizontal bar with end caps (class "spread")
  std::vector<double> x_lo = {}, x_hi = {};
};
// Log-log lines (work-precision): x axis wall time, y axis error.
// floor > 0: points with y <= floor are drawn hollow, at a dashed line labelled "reference floor"
// (their error is not resolved by the reference).
std::string loglog_plot_svg(const std::vector<Series>& series, const std::string& title, const std::string& xlabel,
                            const std::string& ylabel, double floor = 0);
// Several log-log panels stacked on one shared x axis (the work-precision measures): each with its
// title (class "panel-title"), y label, lines, legend and reference floor as above.
struct LogLogPanel {
  std::string title, ylabel;
  std::vector<Series> series;
  double floor = 0;
};
std::string loglog_panels_svg(const std::vector<LogLogPanel>& panels, const std::string& title,
                              const std::string& xlabel);
bool write_loglog_plot(const std::string& path, const std::vector<Series>& series,
                       const std::string& title, const std::string& xlabel,
                       const std::string& ylabel, double floor = 0);

// Linear axes, one panel per entry, each with its lines (Series x, y as they are) and a legend-free
// colour per line; vertical dashed lines at `markers` (e.g. critical values of a sweep).
struct Panel {
  std::string label;
  std::vector<Series> series;
};
bool write_panels_plot(const std::string& path, const std::vector<Panel>& panels, const std::vector<double>& markers,
                       const std::string& title, const std::string& xlabel);

// A bar on stderr, drawn only when stderr is a terminal and the run has taken over ~1 s.
class ProgressBar {
 public:
  ProgressBar(double t0, double t1, std::string label);
  ~ProgressBar();
  void update(double t);
  void finish();

 private:
  double t0_, t1_;
  std::string label_;
  bool tty_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace maggi::run
