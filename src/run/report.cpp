#include "run/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <fmt/format.h>

#include "driver/pipeline.hpp"

namespace maggi::run {

template <class S>
void constraint_residuals(const Problem& pb, S t, const S* x, const S* p, const S* u, S* r, S* work) {
  const CompiledModel& m = *pb.model;
  const auto& k = m.kernels<S>();
  if (m.n_constraints == 0) return;
  k.constraint_residuals(t, x, p, u, r);
  if (m.n_holonomic == 0 || !k.position_residuals) return;
  k.position_residuals(t, x, p, u, work);
  for (int j = 0; j < m.n_holonomic; ++j) r[m.holonomic_rows[std::size_t(j)]] = work[j];
}

template <class S> S energy(const Problem& pb, S t, const S* x, const S* p, const S* u) {
  const auto& k = pb.model->kernels<S>();
  return k.kinetic_energy(t, x, p, u) + k.potential_energy(t, x, p, u);
}

template void constraint_residuals(const Problem&, double, const double*, const double*, const double*, double*,
                                   double*);
template void constraint_residuals(const Problem&, long double, const long double*, const long double*,
                                   const long double*, long double*, long double*);
template double energy(const Problem&, double, const double*, const double*, const double*);
template long double energy(const Problem&, long double, const long double*, const long double*, const long double*);

Columns output_columns(const Problem& pb, const Trajectory<double>& tr, const Outputs& what) {
  const CompiledModel& m = *pb.model;
  const auto& k = m.f64;
  Columns c;
  c.names.push_back("t");
  if (what.state) c.names.insert(c.names.end(), m.state_names.begin(), m.state_names.end());
  if (what.reactions) c.names.insert(c.names.end(), m.reaction_names.begin(), m.reaction_names.end());
  if (what.energy) c.names.push_back("energy");
  // residual_NAME beside lambda_NAME: the constraint's name from the header's reaction_names
  if (what.residuals)
    for (int i = 0; i < m.n_constraints; ++i) {
      const std::string& rn = m.reaction_names[std::size_t(i)];
      c.names.push_back(rn.rfind("lambda_", 0) == 0 ? "residual_" + rn.substr(7) : fmt::format("residual_{}", i + 1));
    }
  const std::size_t nr = tr.t.size();
  c.values.reserve(nr * c.names.size());
  std::vector<double> u = pb.u, buf(std::size_t(std::max(m.n_constraints, 1))), work(buf.size());
  for (std::size_t r = 0; r < nr; ++r) {
    const double t = tr.t[r];
    const double* x = tr.row(r);
    pb.update_inputs(t, u.data());
    c.values.push_back(t);
    if (what.state) c.values.insert(c.values.end(), x, x + m.n_state);
    if (what.reactions && m.n_constraints > 0) {
      k.reactions(t, x, pb.p.data(), u.data(), buf.data());
      c.values.insert(c.values.end(), buf.begin(), buf.begin() + m.n_constraints);
    }
    if (what.energy) c.values.push_back(energy(pb, t, x, pb.p.data(), u.data()));
    if (what.residuals && m.n_constraints > 0) {
      constraint_residuals(pb, t, x, pb.p.data(), u.data(), buf.data(), work.data());
      c.values.insert(c.values.end(), buf.begin(), buf.begin() + m.n_constraints);
    }
  }
  return c;
}

template <class S> std::vector<double> energies(const Problem& pb, const Trajectory<S>& tr) {
  std::vector<S> p(pb.p.begin(), pb.p.end()), u(pb.u.begin(), pb.u.end());
  std::vector<double> e(tr.t.size(), std::numeric_limits<double>::quiet_NaN());
  if (!pb.model->kernels<S>().kinetic_energy) return e;  // a header specialized without energy
  for (std::size_t r = 0; r < tr.t.size(); ++r) {
    pb.update_inputs(tr.t[r], u.data());
    e[r] = double(energy(pb, tr.t[r], tr.row(r), p.data(), u.data()));
  }
  return e;
}

template <class S> ResidualMaxima residual_maxima(const Problem& pb, const Trajectory<S>& tr) {
  const CompiledModel& m = *pb.model;
  const auto& k = m.kernels<S>();
  ResidualMaxima worst;
  if (m.n_constraints == 0) return worst;
  if (!k.constraint_residuals) {  // a header specialized to a scene without residuals: not computed
    worst.position = worst.velocity = std::numeric_limits<double>::quiet_NaN();
    return worst;
  }
  std::vector<S> p(pb.p.begin(), pb.p.end()), u(pb.u.begin(), pb.u.end()), r(std::size_t(m.n_constraints)),
      f(std::size_t(std::max(m.n_holonomic, 1)));
  const bool positions = m.n_holonomic > 0 && k.position_residuals;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    pb.update_inputs(tr.t[i], u.data());
    k.constraint_residuals(tr.t[i], tr.row(i), p.data(), u.data(), r.data());
    for (S v : r) worst.velocity = std::max(worst.velocity, double(std::abs(v)));
    if (!positions) continue;
    k.position_residuals(tr.t[i], tr.row(i), p.data(), u.data(), f.data());
    for (int j = 0; j < m.n_holonomic; ++j) worst.position = std::max(worst.position, double(std::abs(f[std::size_t(j)])));
  }
  return worst;
}

template <class S> double max_residual(const Problem& pb, const Trajectory<S>& tr) {
  return residual_maxima(pb, tr).largest();
}

template std::vector<double> energies(const Problem&, const Trajectory<double>&);
template std::vector<double> energies(const Problem&, const Trajectory<long double>&);
template ResidualMaxima residual_maxima(const Problem&, const Trajectory<double>&);
template ResidualMaxima residual_maxima(const Problem&, const Trajectory<long double>&);
template double max_residual(const Problem&, const Trajectory<double>&);
template double max_residual(const Problem&, const Trajectory<long double>&);

namespace {

bool write_text(const std::string& path, const std::string& text) {
  std::string error;
  return maggi::write_atomically(path, text, error);
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += ch;
    }
  }
  return o;
}

constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                    "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

std::string svg_open(double w, double h) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      w, h);
}

// Round numbers for ticks: about n steps of 1, 2 or 5 x 10^k covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int n) {
  std::vector<double> t;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / n, p = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / p < 1.5 ? p : raw / p < 3.5 ? 2 * p : raw / p < 7.5 ? 5 * p : 10 * p;
  // Ticks k * step by an integer count: adding step to a large t (t_start 1e9, span 1e-6) would not
  // move it, and the loop would never end; a span below the rounding of its ends gets its ends only.
  const double k0 = std::ceil(lo / step), k1 = std::floor((hi + 1e-9 * step) / step);
  if (!std::isfinite(step) || !(step > 0) || !(k1 - k0 <= 4.0 * n) || !(k0 * step + step > k0 * step)) return {lo, hi};
  for (double k = k0; k <= k1; ++k) {
    const double v = k * step;
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return t;
}

}  // namespace

std::string csv_text(const Columns& c, const std::vector<std::string>& comments) {
  std::string s;
  for (const auto& line : comments) s += "# " + line + "\n";
  for (std::size_t j = 0; j < c.names.size(); ++j) s += (j ? "," : "") + c.names[j];
  s += "\n";
  for (std::size_t r = 0; r < c.rows(); ++r) {
    for (std::size_t j = 0; j < c.names.size(); ++j) s += fmt::format("{}{}", j ? "," : "", c.at(r, j));
    s += "\n";
  }
  return s;
}

namespace {

// What a panel shows of a column: energy as relative drift, residuals as magnitudes on a log scale,
// the rest as they are.
enum class Scale { linear, drift, log };

struct ColumnPanel {
  std::string label;  // the quantity, as the y-axis label
  Scale scale = Scale::linear;
  std::vector<double> y;
};

ColumnPanel panel_for(const Columns& c, std::size_t j) {
  ColumnPanel p;
  const std::string& name = c.names[j];
  const std::size_t nr = c.rows();
  p.y.resize(nr);
  for (std::size_t r = 0; r < nr; ++r) p.y[r] = c.at(r, j);
  if (name == "energy" && nr > 0 && std::isfinite(p.y[0])) {
    // (E - E0)/|E0|: a conservative run's energy is a flat line at any absolute scale
    const double e0 = p.y[0], scale = std::abs(e0) > 0 ? std::abs(e0) : 1.0;
    for (double& v : p.y) v = (v - e0) / scale;
    p.label = std::abs(e0) > 0 ? "(E - E0)/|E0|" : "E - E0";
    p.scale = Scale::drift;
  } else if (name.rfind("residual", 0) == 0) {
    for (double& v : p.y) v = std::abs(v);
    p.label = "|" + name + "|";
    p.scale = Scale::log;
  } else {
    p.label = name;
  }
  return p;
}

std::string polyline(const std::vector<std::pair<double, double>>& pts, const char* colour) {
  std::string s;
  for (const auto& [x, y] : pts) s += fmt::format("{:.2f},{:.2f} ", x, y);
  return fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" points=\"{}\"/>\n", colour, s);
}

// Decades covering the positive finite values of y (a residual of exactly 0 sits on the floor).
std::pair<double, double> decades(const std::vector<double>& y) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : y)
    if (v > 0 && std::isfinite(v)) lo = std::min(lo, std::log10(v)), hi = std::max(hi, std::log10(v));
  if (!(hi >= lo)) return {-17, -16};
  lo = std::floor(std::max(lo, -20.0));
  hi = std::max(std::ceil(hi), lo + 1);
  return {lo, hi};
}

// The x-y path of a planar position (columns x and y), equal scales on both axes.
std::string path_panel(const Columns& c, std::size_t jx, std::size_t jy, double left, double top, double size) {
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (std::size_t r = 0; r < c.rows(); ++r) {
    const double x = c.at(r, jx), y = c.at(r, jy);
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, y), yhi = std::max(yhi, y);
  }
  if (!(xhi >= xlo)) xlo = ylo = 0, xhi = yhi = 1;
  double span = std::max({xhi - xlo, yhi - ylo, 1e-12});
  span *= 1.05;
  const double cx = (xlo + xhi) / 2, cy = (ylo + yhi) / 2;
  xlo = cx - span / 2, xhi = cx + span / 2, ylo = cy - span / 2, yhi = cy + span / 2;
  const auto X = [&](double v) { return left + (v - xlo) / span * size; };
  const auto Y = [&](double v) { return top + size - (v - ylo) / span * size; };
  std::string s = fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>\n",
                              left, top, size, size);
  for (double t : nice_ticks(xlo, xhi, 5)) {
    s += fmt::format("<line x1=\"{0}\" x2=\"{0}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#eee\"/>\n", X(t), top, top + size);
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{:g}</text>\n", X(t), top + size + 14, t);
  }
  for (double t : nice_ticks(ylo, yhi, 5)) {
    s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2}\" y2=\"{2}\" stroke=\"#eee\"/>\n", left, left + size, Y(t));
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{:g}</text>\n", left - 6, Y(t) + 4, t);
  }
  std::vector<std::pair<double, double>> pts;
  for (std::size_t r = 0; r < c.rows(); ++r)
    if (std::isfinite(c.at(r, jx)) && std::isfinite(c.at(r, jy))) pts.emplace_back(X(c.at(r, jx)), Y(c.at(r, jy)));
  s += polyline(pts, kPalette[0]);
  if (!pts.empty())
    s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3.5\" fill=\"{}\"/><text x=\"{:.2f}\" y=\"{:.2f}\" fill=\"#555\">start</text>\n",
                     pts.front().first, pts.front().second, kPalette[2], pts.front().first + 6, pts.front().second - 6);
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">x</text>\n", left + size / 2, top + size + 30);
  s += fmt::format("<text transform=\"translate({},{}) rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">y</text>\n",
                   left - 50, top + size / 2);
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">path in the plane (y against x)</text>\n",
                   left + size / 2, top - 8);
  return s;
}

}  // namespace

std::string time_plot_svg(const Columns& c, const std::string& title) {
  const std::size_t np = c.names.size() - 1, nr = c.rows();
  const double W = 760, left = 110, right = 20, ph = 90, gap = 34, top = 40;
  // a planar position: the x-y path above the time panels
  std::size_t jx = 0, jy = 0;
  for (std::size_t j = 1; j < c.names.size(); ++j) {
    if (c.names[j] == "x") jx = j;
    if (c.names[j] == "y") jy = j;
  }
  const bool planar = jx > 0 && jy > 0;
  const double path_size = 320, path_h = planar ? path_size + 70 : 0;
  const double H = top + path_h + double(np) * (ph + gap) + 30;
  const double pw = W - left - right;
  std::string s = svg_open(W, H);
  s += fmt::format("<text x=\"{}\" y=\"22\" font-size=\"14\" text-anchor=\"middle\">{}</text>\n", W / 2,
                   xml_escape(title));
  if (planar) s += path_panel(c, jx, jy, left + (pw - path_size) / 2, top + 20, path_size);
  const double t0 = nr ? c.at(0, 0) : 0, t1 = nr ? c.at(nr - 1, 0) : 1;
  const auto X = [&](double t) { return left + (t1 > t0 ? (t - t0) / (t1 - t0) : 0) * pw; };
  const double panels_top = top + path_h;
  for (std::size_t j = 1; j <= np; ++j) {
    const double y0 = panels_top + double(j - 1) * (ph + gap);
    const ColumnPanel p = panel_for(c, j);
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>\n",
                     left, y0, pw, ph);
    s += fmt::format("<text transform=\"translate({},{}) rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">{}</text>\n",
                     left - 62, y0 + ph / 2, xml_escape(p.label));
    std::vector<std::pair<double, double>> pts;
    if (p.scale == Scale::log) {
      const auto [lo, hi] = decades(p.y);
      const auto Y = [&](double v) {
        const double l = v > 0 ? std::clamp(std::log10(v), lo, hi) : lo;
        return y0 + ph - (l - lo) / (hi - lo) * ph;
      };
      const int step = hi - lo > 8 ? 4 : hi - lo > 4 ? 2 : 1;
      for (double e = lo; e <= hi; e += step) {
        s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2}\" y2=\"{2}\" stroke=\"#eee\"/>\n", left, left + pw, Y(std::pow(10.0, e)));
        s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#555\">1e{:g}</text>\n", left - 6,
                         Y(std::pow(10.0, e)) + 4, e);
      }
      for (std::size_t r = 0; r < nr; ++r)
        if (!std::isnan(p.y[r])) pts.emplace_back(X(c.at(r, 0)), Y(p.y[r]));
    } else {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (double v : p.y)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      if (!(hi >= lo)) lo = 0, hi = 1;
      // a flat line (a conserved energy drifting by rounding only) gets a scale around it, labelled
      const double tiny = p.scale == Scale::drift ? 1e-15 : 1e-300 + 1e-12 * std::max(std::abs(lo), std::abs(hi));
      if (hi - lo <= tiny) {
        const double pad = p.scale == Scale::drift ? 1e-15 : 0.5 * (1 + std::abs(hi)) * 1e-9;
        lo -= pad, hi += pad;
      }
      const auto Y = [&](double v) { return y0 + ph - (v - lo) / (hi - lo) * ph; };
      for (double v : nice_ticks(lo, hi, 3)) {
        s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2}\" y2=\"{2}\" stroke=\"#eee\"/>\n", left, left + pw, Y(v));
        s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#555\">{}</text>\n", left - 6, Y(v) + 4,
                         p.scale == Scale::drift && v != 0 ? fmt::format("{:.1e}", v) : fmt::format("{:.4g}", v));
      }
      for (std::size_t r = 0; r < nr; ++r)
        if (std::isfinite(p.y[r])) pts.emplace_back(X(c.at(r, 0)), Y(p.y[r]));
    }
    s += polyline(pts, kPalette[(j - 1) % 8]);
  }
  const double yb = panels_top + double(np) * (ph + gap) - gap;
  for (double t : nice_ticks(t0, t1, 8)) {
    s += fmt::format("<line x1=\"{0}\" x2=\"{0}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#999\"/>\n", X(t), yb, yb + 4);
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{:g}</text>\n", X(t), yb + 16, t);
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">t</text>\n", left + pw / 2, yb + 28);
  s += "</svg>\n";
  return s;
}

bool write_panels_plot(const std::string& path, const std::vector<Panel>& panels, const std::vector<double>& markers,
                       const std::string& title, const std::string& xlabel) {
  const double W = 720, left = 90, right = 20, ph = 220, gap = 36, top = 40;
  const double H = top + double(panels.size()) * (ph + gap) + 30;
  const double pw = W - left - right;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0;
  for (const auto& p : panels)
    for (const auto& sr : p.series)
      for (double v : sr.x)
        if (std::isfinite(v)) x0 = std::min(x0, v), x1 = std::max(x1, v);
  if (!(x1 > x0)) x0 = 0, x1 = 1;
  const auto X = [&](double v) { return left + (v - x0) / (x1 - x0) * pw; };
  std::string s = svg_open(W, H);
  s += fmt::format("<text x=\"{}\" y=\"22\" font-size=\"14\" text-anchor=\"middle\">{}</text>\n", W / 2,
                   xml_escape(title));
  for (std::size_t j = 0; j < panels.size(); ++j) {
    const double y0 = top + double(j) * (ph + gap);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& sr : panels[j].series)
      for (double v : sr.y)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(hi >= lo)) lo = 0, hi = 1;
    if (hi - lo <= 1e-300 + 1e-12 * std::abs(hi)) lo -= 0.5 * (1 + std::abs(lo)), hi += 0.5 * (1 + std::abs(hi));
    const auto Y = [&](double v) { return y0 + ph - (v - lo) / (hi - lo) * ph; };
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>\n",
                     left, y0, pw, ph);
    s += fmt::format("<text transform=\"translate(16,{}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
                     y0 + ph / 2, xml_escape(panels[j].label));
    for (double v : nice_ticks(lo, hi, 6)) {
      s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.2f}\" y2=\"{2:.2f}\" stroke=\"#eee\"/>\n", left, left + pw, Y(v));
      s += fmt::format("<text x=\"{}\" y=\"{:.2f}\" text-anchor=\"end\" fill=\"#555\">{:g}</text>\n", left - 6, Y(v) + 4, v);
    }
    if (lo < 0 && hi > 0)
      s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.2f}\" y2=\"{2:.2f}\" stroke=\"#555\"/>\n", left, left + pw, Y(0));
    for (double m : markers)
      if (m >= x0 && m <= x1)
        s += fmt::format("<line x1=\"{0:.2f}\" x2=\"{0:.2f}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#d62728\" "
                         "stroke-dasharray=\"4,3\"/>\n",
                         X(m), y0, y0 + ph);
    for (std::size_t k = 0; k < panels[j].series.size(); ++k) {
      const auto& sr = panels[j].series[k];
      std::string pts;
      for (std::size_t i = 0; i < sr.x.size() && i < sr.y.size(); ++i)
        if (std::isfinite(sr.x[i]) && std::isfinite(sr.y[i])) pts += fmt::format("{:.2f},{:.2f} ", X(sr.x[i]), Y(sr.y[i]));
      s += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" points=\"{}\"><title>{}</title></polyline>\n",
                       kPalette[k % 8], pts, xml_escape(sr.label));
    }
  }
  const double yb = top + double(panels.size()) * (ph + gap) - gap;
  for (double t : nice_ticks(x0, x1, 8)) {
    s += fmt::format("<line x1=\"{0}\" x2=\"{0}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#999\"/>\n", X(t), yb, yb + 4);
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{:g}</text>\n", X(t), yb + 16, t);
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", left + pw / 2, yb + 28, xml_escape(xlabel));
  s += "</svg>\n";
  return write_text(path, s);
}

namespace {

bool plotted(double x, double y) {
  return x > 0 && y > 0 && std::isfinite(x) && std::isfinite(y);
}

// One log-log panel at height `top` of the picture, x over the decades [xlo, xhi].
std::string loglog_panel(const LogLogPanel& panel, const std::string& xlabel, double top, double xlo,
                         double xhi) {
  const double W = 720, H = 480, left = 70, right = 150, bottom = 50;
  const double pw = W - left - right, ph = H - 40 - bottom;
  double ylo = 1e300, yhi = -1e300;
  for (const auto& sr : panel.series)
    for (std::size_t i = 0; i < sr.x.size(); ++i)
      if (plotted(sr.x[i], sr.y[i]))
        ylo = std::min(ylo, std::log10(sr.y[i])), yhi = std::max(yhi, std::log10(sr.y[i]));
  if (ylo > yhi) ylo = 0, yhi = 1;
  ylo = std::floor(ylo), yhi = std::max(std::ceil(yhi), ylo + 1);
  const double floor = panel.floor;
  const auto X = [&](double v) { return left + (std::log10(v) - xlo) / (xhi - xlo) * pw; };
  const auto Y = [&](double v) { return top + ph - (std::log10(v) - ylo) / (yhi - ylo) * ph; };
  std::string s = fmt::format(
      "<text class=\"panel-title\" x=\"{}\" y=\"{}\" font-size=\"14\" text-anchor=\"middle\">{}</text>\n",
      left + pw / 2, top - 18, xml_escape(panel.title));
  const int ystep = yhi - ylo > 10 ? 2 : 1;
  for (double e = xlo; e <= xhi; ++e) {
    const double x = left + (e - xlo) / (xhi - xlo) * pw;
    s += fmt::format("<line x1=\"{0}\" x2=\"{0}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#ddd\"/>\n", x, top, top + ph);
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">1e{:g}</text>\n", x, top + ph + 16, e);
  }
  for (double e = ylo; e <= yhi; e += ystep) {
    const double y = top + ph - (e - ylo) / (yhi - ylo) * ph;
    s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2}\" y2=\"{2}\" stroke=\"#ddd\"/>\n", left, left + pw, y);
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{:g}</text>\n", left - 6, y + 4, e);
  }
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#555\"/>\n", left,
                   top, pw, ph);
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", left + pw / 2, top + ph + 38,
                   xml_escape(xlabel));
  s += fmt::format("<text transform=\"translate(16,{}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
                   top + ph / 2, xml_escape(panel.ylabel));
  if (floor > 0 && std::log10(floor) >= ylo && std::log10(floor) <= yhi) {
    s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.2f}\" y2=\"{2:.2f}\" stroke=\"#888\" stroke-dasharray=\"6,4\"/>\n",
                     left, left + pw, Y(floor));
    s += fmt::format("<text x=\"{}\" y=\"{:.2f}\" font-size=\"10\" fill=\"#555\">reference floor (hollow: not resolved)</text>\n",
                     left + 4, Y(floor) - 3);
  }
  std::size_t measured = 0;  // colours and legend rows count the measured lines only
  for (const auto& sr : panel.series) {
    const char* col = kPalette[(sr.dashed && measured > 0 ? measured - 1 : measured) % 8];
    std::string pts, marks;
    for (std::size_t i = 0; i < sr.x.size(); ++i) {
      if (!plotted(sr.x[i], sr.y[i])) continue;
      pts += fmt::format("{:.2f},{:.2f} ", X(sr.x[i]), Y(sr.y[i]));
      // the repeats' spread of the time: a bar from the fastest to the slowest run
      if (i < sr.x_lo.size() && i < sr.x_hi.size() && sr.x_lo[i] > 0 && sr.x_hi[i] >= sr.x_lo[i]) {
        const double a = X(sr.x_lo[i]), b = X(sr.x_hi[i]), y = Y(sr.y[i]);
        marks += fmt::format(
            "<path class=\"spread\" "
            "d=\"M{0:.2f},{2:.2f}H{1:.2f}M{0:.2f},{3:.2f}V{4:.2f}M{1:.2f},{3:.2f}V{4:.2f}\" "
            "stroke=\"{5}\" stroke-width=\"1\" fill=\"none\"/>\n",
            a, b, y, y - 3, y + 3, col);
      }
      if (floor > 0 && sr.y[i] <= floor)  // at the reference floor: hollow, not accuracy
        marks += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3\" fill=\"white\" stroke=\"{}\"/>\n",
                             X(sr.x[i]), Y(sr.y[i]), col);
      else
        marks += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3\" fill=\"{}\"/>\n", X(sr.x[i]), Y(sr.y[i]), col);
    }
    if (sr.dashed) {  // in the colour of the measured line before it
      s += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1\" stroke-dasharray=\"4,3\" points=\"{}\"/>\n",
                       col, pts);
      continue;
    }
    s += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.8\" points=\"{}\"/>\n", col, pts);
    s += marks;
    const double ly = top + 14 + 18 * double(measured++);
    s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2}\" y2=\"{2}\" stroke=\"{3}\" stroke-width=\"2\"/>\n",
                     left + pw + 12, left + pw + 36, ly, col);
    s += fmt::format("<text class=\"legend\" x=\"{}\" y=\"{}\">{}</text>\n", left + pw + 42, ly + 4,
                     xml_escape(sr.label));
  }
  return s;
}

std::pair<double, double> x_decades(const std::vector<LogLogPanel>& panels) {
  double xlo = 1e300, xhi = -1e300;
  for (const auto& p : panels)
    for (const auto& sr : p.series)
      for (std::size_t i = 0; i < sr.x.size(); ++i)
        if (plotted(sr.x[i], sr.y[i])) {
          xlo = std::min(xlo, std::log10(sr.x[i])), xhi = std::max(xhi, std::log10(sr.x[i]));
          if (i < sr.x_lo.size() && sr.x_lo[i] > 0) xlo = std::min(xlo, std::log10(sr.x_lo[i]));
          if (i < sr.x_hi.size() && sr.x_hi[i] > 0) xhi = std::max(xhi, std::log10(sr.x_hi[i]));
        }
  if (xlo > xhi) return {0, 1};
  return {std::floor(xlo), std::max(std::ceil(xhi), std::floor(xlo) + 1)};
}

}  // namespace

std::string loglog_plot_svg(const std::vector<Series>& series, const std::string& title,
                            const std::string& xlabel, const std::string& ylabel, double floor) {
  const std::vector<LogLogPanel> one{{title, ylabel, series, floor}};
  const auto [xlo, xhi] = x_decades(one);
  return svg_open(720, 480) + loglog_panel(one[0], xlabel, 40, xlo, xhi) + "</svg>\n";
}

std::string loglog_panels_svg(const std::vector<LogLogPanel>& panels, const std::string& title,
                              const std::string& xlabel) {
  const double panel_h = 480, top = 70;
  const auto [xlo, xhi] = x_decades(panels);
  std::string s = svg_open(720, top + panel_h * double(panels.size()));
  s += fmt::format("<text x=\"360\" y=\"22\" font-size=\"12\" text-anchor=\"middle\">{}</text>\n",
                   xml_escape(title));
  for (std::size_t k = 0; k < panels.size(); ++k)
    s += loglog_panel(panels[k], xlabel, top + panel_h * double(k), xlo, xhi);
  return s + "</svg>\n";
}

bool write_csv(const std::string& path, const Columns& c, const std::vector<std::string>& comments) {
  return write_text(path, csv_text(c, comments));
}
bool write_time_plot(const std::string& path, const Columns& c, const std::string& title) {
  return write_text(path, time_plot_svg(c, title));
}
bool write_loglog_plot(const std::string& path, const std::vector<Series>& series, const std::string& title,
                       const std::string& xlabel, const std::string& ylabel, double floor) {
  return write_text(path, loglog_plot_svg(series, title, xlabel, ylabel, floor));
}

ProgressBar::ProgressBar(double t0, double t1, std::string label)
    : t0_(t0), t1_(t1), label_(std::move(label)), tty_(::isatty(2) == 1),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double t) {
  if (!tty_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  shown_ = true;
  const double f = std::clamp((t - t0_) / (t1_ - t0_), 0.0, 1.0);
  const int width = 40, full = int(f * width);
  std::fprintf(stderr, "\r%s [%s%s] %3d%%  t = %-10.4g", label_.c_str(), std::string(std::size_t(full), '#').c_str(),
               std::string(std::size_t(width - full), '.').c_str(), int(100 * f), t);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!shown_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace maggi::run
