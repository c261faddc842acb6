// Scatter plots and the model plots of Fig. 6 and 7.
#include "poegrasp/viz/plots.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "poegrasp/core/error.hpp"

namespace poegrasp::viz {

namespace {

std::string tickLabel(double v, double step) {
  char buf[32];
  const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step))), 0, 6);
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < 1e-12 * step ? 0.0 : v);
  return buf;
}

double niceStep(double span) {
  const double raw = span / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

void lineRaw(Image& img, int x0, int y0, int x1, int y1, Color c) {
  const int n = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  for (int k = 0; k <= n; ++k) {
    const double t = n ? static_cast<double>(k) / n : 0.0;
    img.set(static_cast<int>(std::lround(x0 + t * (x1 - x0))), static_cast<int>(std::lround(y0 + t * (y1 - y0))), c);
  }
}

void marker(Image& img, int x, int y, Marker m, int size, Color c) {
  const int h = std::max(1, size / 2);
  switch (m) {
    case Marker::Square: img.fillRect(x - size / 2, y - size / 2, size, size, c); break;
    case Marker::Cross:
      for (int d = -h; d <= h; ++d) {
        img.set(x + d, y + d, c), img.set(x + d, y - d, c);
        img.set(x + d + 1, y + d, c), img.set(x + d + 1, y - d, c);
      }
      break;
    case Marker::Ring:
      for (int a = 0; a < 64; ++a) {
        const double t = a * 2 * M_PI / 64;
        for (int r = h - 1; r <= h; ++r)
          img.set(x + static_cast<int>(std::lround(r * std::cos(t))), y + static_cast<int>(std::lround(r * std::sin(t))), c);
      }
      break;
  }
}

}  // namespace

Image scatterPlot(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  Image img(o.width, o.height);
  const int left = 70, right = 16, top = 34, bottom = 50;
  const int pw = o.width - left - right, ph = o.height - top - bottom;
  if (pw < 20 || ph < 20) throw InputError("plot size " + std::to_string(o.width) + " x " + std::to_string(o.height) + " is too small");
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& s : series)
    for (const auto& p : s.points)
      if (p.allFinite()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (lo.x() > hi.x()) lo.setZero(), hi.setOnes();
  for (int k = 0; k < 2; ++k) {
    const double span = std::max(hi[k] - lo[k], 1e-9 + 1e-6 * std::abs(hi[k]));
    lo[k] -= 0.06 * span;
    hi[k] += 0.06 * span;
  }
  const auto toPx = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2i(left + static_cast<int>(std::lround((p.x() - lo.x()) / (hi.x() - lo.x()) * pw)),
                           top + ph - static_cast<int>(std::lround((p.y() - lo.y()) / (hi.y() - lo.y()) * ph)));
  };
  const Color axis{60, 60, 60}, grid{228, 228, 228};
  for (int k = 0; k < 2; ++k) {
    const double step = niceStep(hi[k] - lo[k]);
    for (double v = std::ceil(lo[k] / step) * step; v <= hi[k]; v += step) {
      const Eigen::Vector2i q = toPx(k == 0 ? Eigen::Vector2d(v, lo.y()) : Eigen::Vector2d(lo.x(), v));
      const std::string label = tickLabel(v, step);
      if (k == 0) {
        lineRaw(img, q.x(), top, q.x(), top + ph, grid);
        lineRaw(img, q.x(), top + ph, q.x(), top + ph + 4, axis);
        drawText(img, q.x() - textWidth(label) / 2, top + ph + 6, label, palette::kText);
      } else {
        lineRaw(img, left, q.y(), left + pw, q.y(), grid);
        lineRaw(img, left - 4, q.y(), left, q.y(), axis);
        drawText(img, left - 6 - textWidth(label), q.y() - kGlyphHeight / 2 - 1, label, palette::kText);
      }
    }
  }
  if (o.diagonal) {
    const double a = std::max(lo.x(), lo.y()), b = std::min(hi.x(), hi.y());
    if (a < b) {
      const Eigen::Vector2i p = toPx({a, a}), q = toPx({b, b});
      lineRaw(img, p.x(), p.y(), q.x(), q.y(), Color{170, 170, 170});
    }
  }
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      if (!s.points[i].allFinite()) continue;
      const double shade = s.shade.empty() ? 1.0 : std::clamp(s.shade[i], 0.0, 1.0);
      const Eigen::Vector2i q = toPx(s.points[i]);
      marker(img, q.x(), q.y(), s.marker, s.size, palette::kBackground.mixed(s.color, 0.15 + 0.85 * shade));
    }
  lineRaw(img, left, top, left, top + ph, axis);
  lineRaw(img, left, top + ph, left + pw, top + ph, axis);
  lineRaw(img, left, top, left + pw, top, axis);
  lineRaw(img, left + pw, top, left + pw, top + ph, axis);
  drawText(img, left + (pw - textWidth(o.title, 2)) / 2, 6, o.title, palette::kText, 2);
  drawText(img, left + (pw - textWidth(o.x_label)) / 2, o.height - kGlyphHeight - 8, o.x_label, palette::kText);
  drawTextVertical(img, 4, top + (ph + textWidth(o.y_label)) / 2, o.y_label, palette::kText);
  int ly = top + 6;
  for (const auto& s : series) {
    if (s.label.empty()) continue;
    const int lx = left + pw - 10 - textWidth(s.label) - 14;
    img.fillRect(lx - 4, ly - 2, textWidth(s.label) + 22, kGlyphHeight + 4, palette::kBackground);
    marker(img, lx + 4, ly + kGlyphHeight / 2, s.marker, std::max(s.size, 5), s.color);
    drawText(img, lx + 14, ly, s.label, palette::kText);
    ly += kGlyphHeight + 5;
  }
  return img;
}

Image plotContactCurvatures(const ContactModel& contact, const std::string& type_name, int width, int height) {
  PlotSeries s;
  double wmax = 0;
  for (const auto& k : contact.kernels()) wmax = std::max(wmax, k.weight);
  for (const auto& k : contact.kernels()) {
    s.points.push_back(k.r);
    s.shade.push_back(wmax > 0 ? k.weight / wmax : 1.0);
  }
  s.color = palette::category(0);
  s.size = 3;
  PlotOptions o;
  o.width = width;
  o.height = height;
  o.title = type_name + ": " + contact.linkName();
  o.x_label = "k1 (1/m)";
  o.y_label = "k2 (1/m)";
  o.diagonal = true;
  return scatterPlot({s}, o);
}

Image plotTypeCurvatures(const GraspTypeModel& type) {
  if (type.contacts.empty()) throw InputError("grasp type '" + type.name + "' has no contact models to plot");
  const int n = type.numContacts(), cols = std::min(n, 3), rows = (n + cols - 1) / cols;
  const int w = 420, h = 360;
  Image out(cols * w, rows * h);
  for (int i = 0; i < n; ++i)
    out.blit(plotContactCurvatures(type.contacts[static_cast<std::size_t>(i)], type.name, w, h), (i % cols) * w,
             (i / cols) * h);
  return out;
}

ConfigurationProjection configurationProjection(const ModelFile& model) {
  if (model.types.empty()) throw InputError("the model has no grasp types");
  const int d = model.types.front().configuration.dimension();
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(d);
  double total = 0;
  for (const auto& t : model.types) {
    if (t.configuration.dimension() != d)
      throw InputError("grasp type '" + t.name + "': configuration dimension differs from the first type's");
    const auto& k = t.configuration.kernels();
    const auto& w = t.configuration.weights();
    for (std::size_t i = 0; i < k.size(); ++i) mean += w[i] * k[i], total += w[i];
  }
  if (!(total > 0)) throw InputError("the model's configuration models have no kernels");
  mean /= total;
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(d, d);
  for (const auto& t : model.types) {
    const auto& k = t.configuration.kernels();
    const auto& w = t.configuration.weights();
    for (std::size_t i = 0; i < k.size(); ++i) cov += w[i] * (k[i] - mean) * (k[i] - mean).transpose();
  }
  cov /= total;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
  ConfigurationProjection p;
  p.mean = mean;
  p.axes = Eigen::MatrixXd::Zero(d, 2);
  const int m = std::min(d, 2);
  for (int j = 0; j < m; ++j) {  // eigenvalues ascend: the largest are last
    Eigen::VectorXd v = es.eigenvectors().col(d - 1 - j);
    // A fixed sign (largest component positive), so that plots do not flip between runs.
    Eigen::Index arg;
    v.cwiseAbs().maxCoeff(&arg);
    if (v[arg] < 0) v = -v;
    p.axes.col(j) = v;
    p.variances[j] = std::max(0.0, es.eigenvalues()[d - 1 - j]);
  }
  return p;
}

Image plotConfigurations(const ModelFile& model, const GraspsFile* planned, int width, int height) {
  const ConfigurationProjection proj = configurationProjection(model);
  std::vector<PlotSeries> series;
  for (std::size_t t = 0; t < model.types.size(); ++t) {
    const auto& c = model.types[t].configuration;
    PlotSeries s;
    s.label = model.types[t].name;
    s.color = palette::category(static_cast<int>(t));
    double wmax = 0;
    for (double w : c.weights()) wmax = std::max(wmax, w);
    for (std::size_t i = 0; i < c.kernels().size(); ++i) {
      s.points.push_back(proj.project(c.kernels()[i]));
      s.shade.push_back(wmax > 0 ? c.weights()[i] / wmax : 1.0);
    }
    s.size = 2;
    series.push_back(std::move(s));
  }
  for (std::size_t t = 0; t < model.types.size(); ++t) {
    PlotSeries g;
    g.color = palette::category(static_cast<int>(t));
    g.marker = Marker::Ring;
    g.size = 12;
    g.points.push_back(proj.project(model.types[t].configuration.grasp()));
    series.push_back(std::move(g));
  }
  if (planned) {
    for (std::size_t t = 0; t < model.types.size(); ++t) {
      PlotSeries s;
      s.color = palette::category(static_cast<int>(t));
      s.marker = Marker::Cross;
      s.size = 7;
      for (const auto& p : planned->grasps)
        if (p.type_name == model.types[t].name && p.grasp.joints.size() == proj.mean.size())
          s.points.push_back(proj.project(p.grasp.joints));
      if (!s.points.empty()) series.push_back(std::move(s));
    }
  }
  PlotOptions o;
  o.width = width;
  o.height = height;
  o.title = planned ? "Configuration models and planned grasps (x)" : "Configuration models";
  o.x_label = "first principal component (rad)";
  o.y_label = "second principal component (rad)";
  return scatterPlot(series, o);
}

}  // namespace poegrasp::viz
