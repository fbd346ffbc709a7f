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
  if (what.residuals)
    for (int i = 0; i < m.n_constraints; ++i) c.names.push_back(fmt::format("residual_{}", i + 1));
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
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

}  // namespace

bool write_csv(const std::string& path, const Columns& c) {
  std::string s;
  for (std::size_t j = 0; j < c.names.size(); ++j) s += (j ? "," : "") + c.names[j];
  s += "\n";
  for (std::size_t r = 0; r < c.rows(); ++r) {
    for (std::size_t j = 0; j < c.names.size(); ++j) s += fmt::format("{}{}", j ? "," : "", c.at(r, j));
    s += "\n";
  }
  return write_text(path, s);
}

bool write_time_plot(const std::string& path, const Columns& c, const std::string& title) {
  const std::size_t np = c.names.size() - 1, nr = c.rows();
  const double W = 720, left = 90, right = 20, ph = 90, gap = 28, top = 40;
  const double H = top + double(np) * (ph + gap) + 30;
  const double pw = W - left - right;
  std::string s = svg_open(W, H);
  s += fmt::format("<text x=\"{}\" y=\"22\" font-size=\"14\" text-anchor=\"middle\">{}</text>\n", W / 2,
                   xml_escape(title));
  const double t0 = nr ? c.at(0, 0) : 0, t1 = nr ? c.at(nr - 1, 0) : 1;
  const auto X = [&](double t) { return left + (t1 > t0 ? (t - t0) / (t1 - t0) : 0) * pw; };
  for (std::size_t j = 1; j <= np; ++j) {
    const double y0 = top + double(j - 1) * (ph + gap);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t r = 0; r < nr; ++r) {
      const double v = c.at(r, j);
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
    if (!(hi >= lo)) lo = 0, hi = 1;
    if (hi - lo <= 1e-300 + 1e-12 * std::abs(hi)) lo -= 0.5 * (1 + std::abs(lo)) * 1e-9, hi += 0.5 * (1 + std::abs(hi)) * 1e-9;
    const auto Y = [&](double v) { return y0 + ph - (v - lo) / (hi - lo) * ph; };
    s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>\n",
                     left, y0, pw, ph);
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" font-size=\"12\">{}</text>\n", left - 8,
                     y0 + ph / 2 + 4, xml_escape(c.names[j]));
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#555\">{:.4g}</text>\n", left - 8,
                     y0 + 10, hi);
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#555\">{:.4g}</text>\n", left - 8,
                     y0 + ph, lo);
    std::string pts;
    for (std::size_t r = 0; r < nr; ++r)
      if (std::isfinite(c.at(r, j))) pts += fmt::format("{:.2f},{:.2f} ", X(c.at(r, 0)), Y(c.at(r, j)));
    s += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" points=\"{}\"/>\n",
                     kPalette[(j - 1) % 8], pts);
  }
  const double yb = top + double(np) * (ph + gap) - gap;
  for (double t : nice_ticks(t0, t1, 8)) {
    s += fmt::format("<line x1=\"{0}\" x2=\"{0}\" y1=\"{1}\" y2=\"{2}\" stroke=\"#999\"/>\n", X(t), yb, yb + 4);
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{:g}</text>\n", X(t), yb + 16, t);
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">t</text>\n", left + pw / 2, yb + 28);
  s += "</svg>\n";
  return write_text(path, s);
}

bool write_loglog_plot(const std::string& path, const std::vector<Series>& series,
                       const std::string& title, const std::string& xlabel, const std::string& ylabel,
                       double floor) {
  const double W = 720, H = 480, left = 70, right = 150, top = 40, bottom = 50;
  const double pw = W - left - right, ph = H - top - bottom;
  double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
  for (const auto& sr : series)
    for (std::size_t i = 0; i < sr.x.size(); ++i) {
      if (!(sr.x[i] > 0) || !(sr.y[i] > 0) || !std::isfinite(sr.x[i]) || !std::isfinite(sr.y[i])) continue;
      xlo = std::min(xlo, std::log10(sr.x[i])), xhi = std::max(xhi, std::log10(sr.x[i]));
      ylo = std::min(ylo, std::log10(sr.y[i])), yhi = std::max(yhi, std::log10(sr.y[i]));
    }
  if (xlo > xhi) xlo = 0, xhi = 1, ylo = 0, yhi = 1;
  xlo = std::floor(xlo), xhi = std::max(std::ceil(xhi), xlo + 1);
  ylo = std::floor(ylo), yhi = std::max(std::ceil(yhi), ylo + 1);
  const auto X = [&](double v) { return left + (std::log10(v) - xlo) / (xhi - xlo) * pw; };
  const auto Y = [&](double v) { return top + ph - (std::log10(v) - ylo) / (yhi - ylo) * ph; };
  std::string s = svg_open(W, H);
  s += fmt::format("<text x=\"{}\" y=\"22\" font-size=\"14\" text-anchor=\"middle\">{}</text>\n",
                   left + pw / 2, xml_escape(title));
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
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", left + pw / 2, H - 12,
                   xml_escape(xlabel));
  s += fmt::format("<text transform=\"translate(16,{}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
                   top + ph / 2, xml_escape(ylabel));
  if (floor > 0 && std::log10(floor) >= ylo && std::log10(floor) <= yhi) {
    s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.2f}\" y2=\"{2:.2f}\" stroke=\"#888\" stroke-dasharray=\"6,4\"/>\n",
                     left, left + pw, Y(floor));
    s += fmt::format("<text x=\"{}\" y=\"{:.2f}\" font-size=\"10\" fill=\"#555\">reference floor (hollow: not resolved)</text>\n",
                     left + 4, Y(floor) - 3);
  }
  std::size_t measured = 0;  // colours and legend rows count the measured lines only
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& sr = series[k];
    const char* col = kPalette[(sr.dashed && measured > 0 ? measured - 1 : measured) % 8];
    std::string pts, marks;
    for (std::size_t i = 0; i < sr.x.size(); ++i) {
      if (!(sr.x[i] > 0) || !(sr.y[i] > 0) || !std::isfinite(sr.x[i]) || !std::isfinite(sr.y[i])) continue;
      pts += fmt::format("{:.2f},{:.2f} ", X(sr.x[i]), Y(sr.y[i]));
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
    s += fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", left + pw + 42, ly + 4, xml_escape(sr.label));
  }
  s += "</svg>\n";
  return write_text(path, s);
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
