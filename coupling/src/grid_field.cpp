// SPDX-License-Identifier: GPL-3.0-or-later
// GridField: a ship-frame flow on a regular grid, carried with the ship: one steady grid
// (the frozen level) or the live level's snapshots, one per fluid step.
// Format and sampling rules: docs/reference/flow_grid.md.
#include "ice_coupling/fluid_field.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace IceFoam {
namespace coupling {

namespace {

const char *const MAGIC[2] = {"# icefoam flow grid 1", "# icefoam flow grid 2"};
const char *const COLUMNS[2] = {"ux uy uz gx gy gz", "ux uy uz gx gy gz alpha"};
const char *const BINARY_DATA = "data float32";  // version 2: little-endian IEEE float32 follow
const double WET_ALPHA = 0.5;  // a version-2 node holds water (not air) where alpha >= this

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

// The header of a flow grid file up to its data line: the format version (1 or 2) and
// each key's line number and text; `in` is left at the first byte of the data.
struct Header {
  int version = 0;
  int data_line = 0;
  std::map<std::string, std::pair<int, std::string>> keys;

  std::vector<double> get(const std::string &path, const char *key, size_t count) const
  {
    const auto it = keys.find(key);
    if (it == keys.end()) fail(path, 0, std::string("the header has no '") + key + "' line");
    return numbers(path, it->second.first, it->second.second, count, key);
  }
};

Header read_header(std::istream &in, const std::string &path)
{
  Header h;
  std::string text;
  if (std::getline(in, text)) h.version = text == MAGIC[0] ? 1 : text == MAGIC[1] ? 2 : 0;
  if (!h.version) fail(path, 1, std::string("first line must be '") + MAGIC[0] + "' or '" + MAGIC[1] + "'");
  const std::string data = h.version == 1 ? "data" : BINARY_DATA;
  int line = 1;
  while (std::getline(in, text)) {
    ++line;
    if (text.empty() || text[0] == '#') continue;
    if (text == data) { h.data_line = line; return h; }
    std::istringstream words(text);
    std::string key, rest;
    words >> key;
    std::getline(words, rest);
    h.keys[key] = std::make_pair(line, rest);
  }
  fail(path, line, "no '" + data + "' line");
}

bool little_endian()
{
  const uint32_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

GridField::GridField(const std::string &path, double stem0, double ship_speed, double density, double gravity) :
  stem0_(stem0), speed_(ship_speed), stem_(stem0), density_(density), gravity_(gravity)
{
  if (!(density > 0.0) || !(gravity > 0.0))
    throw std::invalid_argument("GridField: density and gravity must be > 0");
  load(path);
}

double GridField::snapshotTime(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, 0, "cannot open the snapshot");
  const Header h = read_header(in, path);
  if (h.version != 2) fail(path, 1, "not a live snapshot (format version 2)");
  const double t = h.get(path, "time", 1)[0];
  if (!std::isfinite(t)) fail(path, h.keys.at("time").first, "time must be finite");
  return t;
}

void GridField::load(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, 0, "cannot open the flow grid file");
  const Header h = read_header(in, path);
  const int v = h.version - 1;
  for (const char *key : {"speed", "mirror_y", "origin", "spacing", "counts", "columns", v ? "time" : "surface"})
    if (!h.keys.count(key)) fail(path, 0, std::string("the header has no '") + key + "' line");
  std::istringstream columns(h.keys.at("columns").second);
  std::string col, cols;
  while (columns >> col) cols += (cols.empty() ? "" : " ") + col;
  if (cols != COLUMNS[v]) fail(path, h.keys.at("columns").first, std::string("columns must be '") + COLUMNS[v] + "'");

  const double file_speed = h.get(path, "speed", 1)[0];
  if (!(std::fabs(file_speed - speed_) <= 1e-6 * std::fabs(speed_) + 1e-9)) {
    std::ostringstream msg;
    msg.precision(9);
    msg << "the flow was computed at a ship speed of " << file_speed << " m/s; this run's ship moves at "
        << speed_ << " m/s: make the field at this speed (scripts/sample_flow.py)";
    fail(path, h.keys.at("speed").first, msg.str());
  }
  time_ = v ? h.get(path, "time", 1)[0] : NAN;
  mirror_y_ = h.get(path, "mirror_y", 1)[0] != 0.0;
  const std::vector<double> o = h.get(path, "origin", 3), d = h.get(path, "spacing", 3), n = h.get(path, "counts", 3);
  for (int a = 0; a < 3; ++a) {
    origin_[a] = o[a];
    spacing_[a] = d[a];
    n_[a] = static_cast<int>(n[a]);
    if (!std::isfinite(o[a])) fail(path, h.keys.at("origin").first, "origin must be finite");
    if (!(d[a] > 0.0) || !std::isfinite(d[a])) fail(path, h.keys.at("spacing").first, "spacing must be > 0");
    if (n[a] != n_[a] || n_[a] < 2) fail(path, h.keys.at("counts").first, "counts must be whole numbers >= 2");
  }
  if (mirror_y_ && origin_.y() < -1e-9 * spacing_.y())
    fail(path, h.keys.at("origin").first, "a mirrored half grid (mirror_y 1) starts at y >= 0");

  const int ncol = v ? 7 : 6;
  std::vector<double> rows(ncol * static_cast<size_t>(nodes()));
  int line = h.data_line;
  if (v == 0) {  // text rows
    std::string text;
    for (long node_index = 0; node_index < nodes(); ++node_index) {
      if (!std::getline(in, text))
        fail(path, line, "the data end after " + std::to_string(node_index) + " of " + std::to_string(nodes()) +
             " rows (nx ny nz = counts)");
      ++line;
      const std::vector<double> row = numbers(path, line, text, 6, "a data row");
      std::copy(row.begin(), row.end(), rows.begin() + 6 * node_index);
    }
    std::string text_after;
    while (std::getline(in, text_after)) {
      ++line;
      if (text_after.find_first_not_of(" \t\r") != std::string::npos)
        fail(path, line, "more data rows than counts give (" + std::to_string(nodes()) + ")");
    }
  } else {  // float32 block
    if (!little_endian()) fail(path, line, "float32 data are little-endian; this machine is not");
    std::vector<float> block(rows.size());
    in.read(reinterpret_cast<char *>(block.data()), static_cast<std::streamsize>(block.size() * sizeof(float)));
    if (static_cast<size_t>(in.gcount()) != block.size() * sizeof(float))
      fail(path, line, "the data end after " + std::to_string(in.gcount()) + " of " +
           std::to_string(block.size() * sizeof(float)) + " bytes (7 float32 per node, nx ny nz = counts)");
    if (in.peek() != std::char_traits<char>::eof())
      fail(path, line, "more data than counts give (" + std::to_string(nodes()) + " nodes)");
    std::copy(block.begin(), block.end(), rows.begin());
  }

  // nodes: water or not (NaN); version 2 also: air (alpha < WET_ALPHA) holds no water
  values_.assign(6 * static_cast<size_t>(nodes()), NAN);
  air_.assign(static_cast<size_t>(nodes()), 0);
  for (long node_index = 0; node_index < nodes(); ++node_index) {
    const double *row = &rows[ncol * node_index];
    int nans = 0;
    for (int c = 0; c < ncol; ++c) nans += std::isnan(row[c]);
    const std::string where = v ? "node " + std::to_string(node_index) + ": " : "";
    if (nans != 0 && nans != ncol)
      fail(path, v ? 0 : h.data_line + 1 + node_index, where + "a node without water has nan in all " + std::to_string(ncol) + " columns");
    if (nans) continue;
    for (int c = 0; c < ncol; ++c)
      if (!std::isfinite(row[c])) fail(path, v ? 0 : h.data_line + 1 + node_index, where + "a value is infinite");
    if (v == 0 || row[6] >= WET_ALPHA) std::copy(row, row + 6, values_.begin() + 6 * node_index);
    else air_[node_index] = 1;
  }

  // the free surface per column: version 1 flat; version 2 eta = z_0 + integral of alpha dz
  // (trapezoid over the nodes), none where the column crosses the hull (a NaN node)
  const size_t columns_count = static_cast<size_t>(n_[0]) * n_[1];
  if (v == 0) {
    surface_.assign(columns_count, h.get(path, "surface", 1)[0]);
    return;
  }
  surface_.assign(columns_count, NAN);
  for (size_t c = 0; c < columns_count; ++c) {
    double eta = origin_.z(), below = NAN;
    for (int k = 0; k < n_[2]; ++k) {
      const double alpha = rows[ncol * (k * columns_count + c) + 6];
      if (std::isnan(alpha)) { eta = NAN; break; }
      if (k > 0) eta += 0.5 * (below + alpha) * spacing_.z();
      below = alpha;
    }
    surface_[c] = eta;
  }
}

// Bilinear over the four columns of the grid cell i0 (x, y) at fractions t, weights
// renormalised over those with a surface; the calm level 0 with none.
double GridField::surfaceAt(const int *i0, const double *t) const
{
  double acc = 0.0, weight = 0.0;
  for (int c = 0; c < 4; ++c) {
    const int di = c & 1, dj = (c >> 1) & 1;
    const double w = (di ? t[0] : 1 - t[0]) * (dj ? t[1] : 1 - t[1]);
    const double eta = surface_[static_cast<size_t>(i0[1] + dj) * n_[0] + i0[0] + di];
    if (w == 0.0 || std::isnan(eta)) continue;
    acc += w * eta;
    weight += w;
  }
  return weight < 1e-9 ? 0.0 : acc / weight;
}

FluidSample GridField::sample(const Eigen::Vector3d &x) const
{
  FluidSample s;
  s.density = density_;
  s.gravity = gravity_;
  s.has_pressure_gradient = true;
  s.pressure_gradient = Eigen::Vector3d(0.0, 0.0, -density_ * gravity_);  // hydrostatic: still water

  Eigen::Vector3d p(x.x() - stem_, x.y(), x.z());
  const double sign_y = (mirror_y_ && p.y() < 0.0) ? -1.0 : 1.0;
  p.y() *= sign_y;

  int i0[3];
  double t[3];
  const double top = origin_.z() + (n_[2] - 1) * spacing_.z();
  for (int a = 0; a < 3; ++a) {
    if (a == 2) {
      s.surface_elevation = surfaceAt(i0, t);
      if (p.z() > top) p.z() = top;  // above the top layer: the water just below the surface
    }
    const double f = (p[a] - origin_[a]) / spacing_[a];
    if (!(f >= 0.0 && f <= n_[a] - 1)) return s;  // outside the grid: still water
    i0[a] = std::min(static_cast<int>(f), n_[a] - 2);
    t[a] = f - i0[a];
  }
  const bool in_air = x.z() > s.surface_elevation;
  // trilinear over the wet corners, weights renormalised; a point in the air whose corners
  // are all air takes the first layer below with water (the water just below the surface)
  double acc[6], weight;
  for (;;) {
    weight = 0.0;
    bool all_air = true;
    for (int k = 0; k < 6; ++k) acc[k] = 0.0;
    for (int c = 0; c < 8; ++c) {
      const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
      const double w = (di ? t[0] : 1 - t[0]) * (dj ? t[1] : 1 - t[1]) * (dk ? t[2] : 1 - t[2]);
      if (w == 0.0) continue;
      const size_t n = index(i0[0] + di, i0[1] + dj, i0[2] + dk);
      const double *v = &values_[6 * n];
      if (std::isnan(v[0])) {
        all_air = all_air && air_[n];
        continue;
      }
      for (int k = 0; k < 6; ++k) acc[k] += w * v[k];
      weight += w;
    }
    if (weight >= 1e-9) break;
    // no wet node around the point (the hull, outside the fluid, the bottom reached): still water
    if (!in_air || !all_air || (i0[2] == 0 && t[2] == 0.0)) return s;
    if (t[2] > 0.0) t[2] = 0.0;  // the cell's lower layer alone (it had no weight at t = 1)
    else --i0[2];
  }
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

std::string snapshotPath(const std::string &directory, long k)
{
  char name[32];
  std::snprintf(name, sizeof(name), "snapshot_%06ld.bin", k);
  return directory + "/" + name;
}

namespace {

bool readable(const std::string &path, std::string *text)
{
  std::ifstream in(path);
  if (!in) return false;
  if (text) {
    std::ostringstream all;
    all << in.rdbuf();
    *text = all.str();
  }
  return true;
}

}  // namespace

SnapshotState snapshotState(const std::string &directory, long k, std::string *marker)
{
  const std::string path = snapshotPath(directory, k);
  if (readable(path, nullptr)) return SnapshotState::Ready;
  const bool failed = readable(directory + "/failed", marker);
  if (!failed && !readable(directory + "/done", marker)) return SnapshotState::Pending;
  if (readable(path, nullptr)) return SnapshotState::Ready;  // renamed into place before the marker came
  return failed ? SnapshotState::Failed : SnapshotState::Done;
}

}  // namespace coupling
}  // namespace IceFoam
