// SPDX-License-Identifier: GPL-3.0-or-later
// GridField: a steady ship-frame flow on a regular grid, carried with the ship.
// Format and sampling rules: docs/reference/flow_grid.md.
#include "ice_coupling/fluid_field.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace IceFoam {
namespace coupling {

namespace {

const char *const MAGIC = "# icefoam flow grid 1";
const char *const COLUMNS = "ux uy uz gx gy gz";

[[noreturn]] void fail(const std::string &path, int line, const std::string &what)
{
  std::ostringstream msg;
  msg << path;
  if (line > 0) msg << ":" << line;
  msg << ": " << what << " (format: docs/reference/flow_grid.md)";
  throw std::runtime_error(msg.str());
}

std::vector<double> numbers(const std::string &path, int line, const std::string &text, size_t count,
                            const std::string &key)
{
  std::istringstream in(text);
  std::vector<double> out;
  std::string word;
  while (in >> word) {
    char *end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0') fail(path, line, key + ": '" + word + "' is not a number");
    out.push_back(v);
  }
  if (out.size() != count)
    fail(path, line, key + " needs " + std::to_string(count) + " numbers, got " + std::to_string(out.size()));
  return out;
}

}  // namespace

GridField::GridField(const std::string &path, double stem0, double ship_speed, double density, double gravity) :
  stem0_(stem0), speed_(ship_speed), stem_(stem0), density_(density), gravity_(gravity)
{
  if (!(density > 0.0) || !(gravity > 0.0))
    throw std::invalid_argument("GridField: density and gravity must be > 0");
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot open the flow grid file");
  std::string text;
  int line = 1;
  if (!std::getline(in, text) || text != MAGIC) fail(path, 1, std::string("first line must be '") + MAGIC + "'");

  std::map<std::string, std::pair<int, std::string>> header;
  bool data = false;
  while (std::getline(in, text)) {
    ++line;
    if (text.empty() || text[0] == '#') continue;
    std::istringstream words(text);
    std::string key;
    words >> key;
    if (key == "data") { data = true; break; }
    std::string rest;
    std::getline(words, rest);
    header[key] = std::make_pair(line, rest);
  }
  if (!data) fail(path, line, "no 'data' line");
  for (const char *key : {"speed", "surface", "mirror_y", "origin", "spacing", "counts", "columns"})
    if (!header.count(key)) fail(path, 0, std::string("the header has no '") + key + "' line");
  auto get = [&](const char *key, size_t count) {
    return numbers(path, header[key].first, header[key].second, count, key);
  };
  std::istringstream columns(header["columns"].second);
  std::string col, cols;
  while (columns >> col) cols += (cols.empty() ? "" : " ") + col;
  if (cols != COLUMNS) fail(path, header["columns"].first, std::string("columns must be '") + COLUMNS + "'");

  const double file_speed = get("speed", 1)[0];
  if (!(std::fabs(file_speed - ship_speed) <= 1e-6 * std::fabs(ship_speed) + 1e-9)) {
    std::ostringstream msg;
    msg.precision(9);
    msg << "the flow was computed at a ship speed of " << file_speed << " m/s; this run's ship moves at "
        << ship_speed << " m/s: make the field at this speed (scripts/sample_flow.py)";
    fail(path, header["speed"].first, msg.str());
  }
  surface_ = get("surface", 1)[0];
  mirror_y_ = get("mirror_y", 1)[0] != 0.0;
  const std::vector<double> o = get("origin", 3), h = get("spacing", 3), n = get("counts", 3);
  for (int a = 0; a < 3; ++a) {
    origin_[a] = o[a];
    spacing_[a] = h[a];
    n_[a] = static_cast<int>(n[a]);
    if (!std::isfinite(o[a])) fail(path, header["origin"].first, "origin must be finite");
    if (!(h[a] > 0.0) || !std::isfinite(h[a])) fail(path, header["spacing"].first, "spacing must be > 0");
    if (n[a] != n_[a] || n_[a] < 2) fail(path, header["counts"].first, "counts must be whole numbers >= 2");
  }
  if (mirror_y_ && origin_.y() < -1e-9 * spacing_.y())
    fail(path, header["origin"].first, "a mirrored half grid (mirror_y 1) starts at y >= 0");

  values_.resize(6 * static_cast<size_t>(nodes()));
  for (long node_index = 0; node_index < nodes(); ++node_index) {
    if (!std::getline(in, text))
      fail(path, line, "the data end after " + std::to_string(node_index) + " of " + std::to_string(nodes()) +
           " rows (nx ny nz = counts)");
    ++line;
    const std::vector<double> row = numbers(path, line, text, 6, "a data row");
    int nans = 0;
    for (int c = 0; c < 6; ++c) nans += std::isnan(row[c]);
    if (nans != 0 && nans != 6) fail(path, line, "a node without water has nan in all 6 columns");
    if (nans == 0)
      for (int c = 0; c < 6; ++c)
        if (!std::isfinite(row[c])) fail(path, line, "a value is infinite");
    std::copy(row.begin(), row.end(), values_.begin() + 6 * node_index);
  }
  while (std::getline(in, text)) {
    ++line;
    if (text.find_first_not_of(" \t\r") != std::string::npos)
      fail(path, line, "more data rows than counts give (" + std::to_string(nodes()) + ")");
  }
}

FluidSample GridField::sample(const Eigen::Vector3d &x) const
{
  FluidSample s;
  s.surface_elevation = surface_;
  s.density = density_;
  s.gravity = gravity_;
  s.has_pressure_gradient = true;
  s.pressure_gradient = Eigen::Vector3d(0.0, 0.0, -density_ * gravity_);  // hydrostatic: still water

  Eigen::Vector3d p(x.x() - stem_, x.y(), x.z());
  const double sign_y = (mirror_y_ && p.y() < 0.0) ? -1.0 : 1.0;
  p.y() *= sign_y;
  const double top = origin_.z() + (n_[2] - 1) * spacing_.z();
  if (p.z() > top) p.z() = top;  // above the top layer: the water just below the surface

  int i0[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const double f = (p[a] - origin_[a]) / spacing_[a];
    if (!(f >= 0.0 && f <= n_[a] - 1)) return s;  // outside the grid: still water
    i0[a] = std::min(static_cast<int>(f), n_[a] - 2);
    t[a] = f - i0[a];
  }
  // trilinear over the wet corners, weights renormalised
  double acc[6] = {0, 0, 0, 0, 0, 0}, weight = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    const double w = (di ? t[0] : 1 - t[0]) * (dj ? t[1] : 1 - t[1]) * (dk ? t[2] : 1 - t[2]);
    const double *v = node(i0[0] + di, i0[1] + dj, i0[2] + dk);
    if (w == 0.0 || std::isnan(v[0])) continue;
    for (int k = 0; k < 6; ++k) acc[k] += w * v[k];
    weight += w;
  }
  if (weight < 1e-9) return s;  // no wet node around the point
  for (int k = 0; k < 6; ++k) acc[k] /= weight;
  s.velocity = Eigen::Vector3d(acc[0], sign_y * acc[1], acc[2]);
  s.pressure_gradient += Eigen::Vector3d(acc[3], sign_y * acc[4], acc[5]);
  return s;
}

double GridField::faceSpeed() const
{
  double best = 0.0;
  for (int k = 0; k < n_[2]; ++k)
    for (int j = 0; j < n_[1]; ++j)
      for (int i = 0; i < n_[0]; ++i) {
        // where undisturbed ice enters: the front and the sides (not the wake aft, the keel
        // below or the surface on top)
        const bool face = i == n_[0] - 1 || j == n_[1] - 1 || (j == 0 && !mirror_y_);
        const double *v = node(i, j, k);
        if (face && !std::isnan(v[0])) best = std::max(best, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
      }
  return best;
}

Eigen::Vector3d GridField::lower() const
{
  const double y_top = origin_.y() + (n_[1] - 1) * spacing_.y();
  return Eigen::Vector3d(stem_ + origin_.x(), mirror_y_ ? -y_top : origin_.y(), origin_.z());
}

Eigen::Vector3d GridField::upper() const
{
  return Eigen::Vector3d(stem_ + origin_.x() + (n_[0] - 1) * spacing_.x(),
                         origin_.y() + (n_[1] - 1) * spacing_.y(), origin_.z() + (n_[2] - 1) * spacing_.z());
}

}  // namespace coupling
}  // namespace IceFoam
