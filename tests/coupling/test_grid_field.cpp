// SPDX-License-Identifier: GPL-3.0-or-later
// GridField (the frozen and live levels' field) against analytic fields: trilinear
// interpolation is exact for fields linear in x, y, z, so a linear field must come
// back to round-off at any point, on a grid carried with the ship and on the
// mirrored half of a half grid; a live snapshot's surface from alpha is exact for a
// linear surface smeared over one cell. Format: docs/reference/flow_grid.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <cstdlib>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>

#include "ice_coupling/fluid_field.h"

using IceFoam::coupling::FluidSample;
using IceFoam::coupling::GridField;
using IceFoam::coupling::SnapshotState;
using Vec = Eigen::Vector3d;

namespace {

const double RHO = 1025.0, G = 9.81, V = 2.5;

// 6 values (u, non-hydrostatic grad p) at ship-frame point p
using Field = std::function<void(const Vec &p, double *out)>;

struct Grid {
  Vec origin{-20.0, 0.0, -6.0}, spacing{2.0, 1.5, 1.0};
  int n[3] = {12, 9, 6};
  bool mirror_y = true;
  double speed = V;
};

std::string write_grid(const std::string &name, const Grid &g, const Field &f,
                       const std::function<bool(int, int, int)> &dry = nullptr)
{
  const std::string path = ::testing::TempDir() + name;
  std::ofstream out(path);
  out.precision(17);
  out << "# icefoam flow grid 1\n# test grid\nspeed " << g.speed << "\nhull_sha256 0\nsurface 0\nmirror_y "
      << (g.mirror_y ? 1 : 0) << "\norigin " << g.origin.x() << " " << g.origin.y() << " " << g.origin.z()
      << "\nspacing " << g.spacing.x() << " " << g.spacing.y() << " " << g.spacing.z() << "\ncounts " << g.n[0]
      << " " << g.n[1] << " " << g.n[2] << "\ncolumns ux uy uz gx gy gz\ndata\n";
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        if (dry && dry(i, j, k)) { out << "nan nan nan nan nan nan\n"; continue; }
        const Vec p = g.origin + Vec(i * g.spacing.x(), j * g.spacing.y(), k * g.spacing.z());
        double v[6];
        f(p, v);
        for (int c = 0; c < 6; ++c) out << v[c] << (c < 5 ? " " : "\n");
      }
  return path;
}

// A live snapshot (format version 2) of the field f under the free surface eta(x, y):
// alpha = clamp(1/2 + (eta - z) / dz, 0, 1), an interface smeared over one cell, whose
// trapezoid integral over the nodes is exactly eta - z_0 (one node in the ramp).
std::string write_snapshot(const std::string &name, const Grid &g, const Field &f,
                           const std::function<double(double, double)> &eta, double time,
                           const std::function<bool(int, int, int)> &dry = nullptr)
{
  const std::string path = ::testing::TempDir() + name;
  std::ofstream out(path, std::ios::binary);
  out.precision(17);
  out << "# icefoam flow grid 2\n# test snapshot\nspeed " << g.speed << "\nhull_sha256 0\ntime " << time
      << "\nmirror_y " << (g.mirror_y ? 1 : 0) << "\norigin " << g.origin.x() << " " << g.origin.y() << " "
      << g.origin.z() << "\nspacing " << g.spacing.x() << " " << g.spacing.y() << " " << g.spacing.z() << "\ncounts "
      << g.n[0] << " " << g.n[1] << " " << g.n[2] << "\ncolumns ux uy uz gx gy gz alpha\ndata float32\n";
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        float row[7];
        const Vec p = g.origin + Vec(i * g.spacing.x(), j * g.spacing.y(), k * g.spacing.z());
        double v[6];
        f(p, v);
        for (int c = 0; c < 6; ++c) row[c] = static_cast<float>(v[c]);
        row[6] = static_cast<float>(std::min(1.0, std::max(0.0, 0.5 + (eta(p.x(), p.y()) - p.z()) / g.spacing.z())));
        if (dry && dry(i, j, k))
          for (float &c : row) c = NAN;
        out.write(reinterpret_cast<const char *>(row), sizeof(row));
      }
  return path;
}

// a linear field, even in y for ux, uz, gx, gz and odd for uy, gy (what mirroring needs)
void linear(const Vec &p, double *v)
{
  v[0] = 0.3 + 0.01 * p.x() - 0.02 * p.z();
  v[1] = 0.05 * p.y();
  v[2] = -0.1 + 0.002 * p.x() + 0.03 * p.z();
  v[3] = 40.0 - 2.0 * p.x() + 3.0 * p.z();
  v[4] = -7.0 * p.y();
  v[5] = 5.0 + 0.5 * p.x() - p.z();
}

std::string error_of(const std::string &path, double speed = V)
{
  try {
    GridField f(path, 0.0, speed, RHO, G);
  } catch (const std::exception &e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GridField, LinearFieldExactOnAMovingGrid)
{
  const Grid g;
  GridField field(write_grid("linear.grid", g, linear), -3.0, V, RHO, G);
  const double t = 4.2;
  field.update(t);
  const double stem = -3.0 + V * t;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-19.9, 1.9), uy(0.1, 11.9), uz(-5.9, -1.1);
  for (int n = 0; n < 200; ++n) {
    const Vec p(ux(rng), uy(rng), uz(rng));  // ship frame
    double exact[6];
    linear(p, exact);
    const FluidSample s = field.sample(p + Vec(stem, 0.0, 0.0));
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.velocity[a], exact[a], 1e-12);
    EXPECT_NEAR(s.pressure_gradient.x(), exact[3], 1e-10);
    EXPECT_NEAR(s.pressure_gradient.y(), exact[4], 1e-10);
    EXPECT_NEAR(s.pressure_gradient.z(), exact[5] - RHO * G, 1e-10);  // plus the hydrostatic part
    EXPECT_TRUE(s.has_pressure_gradient);
    EXPECT_EQ(s.surface_elevation, 0.0);
  }
}

TEST(GridField, MirroredHalfGivesTheMirrorImage)
{
  const Grid g;
  GridField field(write_grid("mirror.grid", g, linear), 0.0, V, RHO, G);
  field.update(0.0);
  for (double y : {0.3, 2.7, 11.0}) {
    const FluidSample port = field.sample(Vec(-7.3, y, -2.2)), stbd = field.sample(Vec(-7.3, -y, -2.2));
    double exact[6];
    linear(Vec(-7.3, -y, -2.2), exact);  // the linear field is mirror-consistent: exact on both sides
    EXPECT_NEAR(stbd.velocity.y(), exact[1], 1e-12);
    EXPECT_NEAR(stbd.velocity.y(), -port.velocity.y(), 1e-12);
    EXPECT_NEAR(stbd.pressure_gradient.y(), -port.pressure_gradient.y(), 1e-10);
    EXPECT_NEAR(stbd.velocity.x(), port.velocity.x(), 1e-12);
    EXPECT_NEAR(stbd.pressure_gradient.z(), port.pressure_gradient.z(), 1e-10);
  }
}

TEST(GridField, AboveTheTopLayerAndOutsideTheBox)
{
  Grid g;
  g.origin.z() = -5.01;  // top layer at z = -0.01, just below the surface
  GridField field(write_grid("top.grid", g, linear), 0.0, V, RHO, G);
  field.update(0.0);
  const Vec top(-5.0, 4.0, -0.01);
  for (double z : {0.2, 1.0}) {
    const FluidSample s = field.sample(Vec(top.x(), top.y(), z)), t = field.sample(top);
    EXPECT_NEAR((s.velocity - t.velocity).norm(), 0.0, 1e-13) << "a point above the surface takes the top layer";
  }
  for (const Vec &out : {Vec(-20.5, 1, -2), Vec(2.5, 1, -2), Vec(-5, 12.5, -2), Vec(-5, -12.5, -2), Vec(-5, 1, -5.5)}) {
    const FluidSample s = field.sample(out);
    EXPECT_EQ(s.velocity.norm(), 0.0) << "still water outside the grid at " << out.transpose();
    EXPECT_EQ((s.pressure_gradient - Vec(0, 0, -RHO * G)).norm(), 0.0);
  }
}

TEST(GridField, NodesWithoutWaterDropOut)
{
  Grid g;
  auto constant = [](const Vec &, double *v) { v[0] = 1.5; v[1] = -0.25; v[2] = 0.125; v[3] = 8; v[4] = -4; v[5] = 2; };
  // a dry block (the hull) covering nodes i 3..5, j 0..2, k 2..5
  auto hull = [](int i, int j, int k) { return i >= 3 && i <= 5 && j <= 2 && k >= 2; };
  GridField field(write_grid("dry.grid", g, constant, hull), 0.0, V, RHO, G);
  field.update(0.0);
  const Vec o = g.origin;
  // next to the block: the wet corners carry the constant exactly
  const FluidSample edge = field.sample(o + Vec(5.0, 3.5, 2.5));  // between i 2..3, j 2..3, k 2..3
  EXPECT_NEAR(edge.velocity.x(), 1.5, 1e-14);
  EXPECT_NEAR(edge.pressure_gradient.x(), 8.0, 1e-12);
  // inside the block, every corner dry: still water
  const FluidSample inside = field.sample(o + Vec(8.5, 1.0, 3.5));
  EXPECT_EQ(inside.velocity.norm(), 0.0);
  EXPECT_EQ((inside.pressure_gradient - Vec(0, 0, -RHO * G)).norm(), 0.0);
}

TEST(GridField, FaceSpeedAndBox)
{
  Grid g;
  g.mirror_y = false;
  g.origin.y() = -6.0;
  // |u| = 0.1 on the front and side faces, 1 inside, 0.5 on the aft face, the bottom and
  // the top layer (wake, keel, surface: not counted)
  auto f = [&g](const Vec &p, double *v) {
    const double xe = g.origin.x() + (g.n[0] - 1) * g.spacing.x(), ye = g.origin.y() + (g.n[1] - 1) * g.spacing.y();
    const double ze = g.origin.z() + (g.n[2] - 1) * g.spacing.z();
    const bool face = p.x() == xe || p.y() == g.origin.y() || p.y() == ye;
    const bool other = p.x() == g.origin.x() || p.z() == g.origin.z() || std::fabs(p.z() - ze) < 1e-12;
    v[0] = face ? 0.1 : (other ? 0.5 : 1.0);
    v[1] = v[2] = v[3] = v[4] = v[5] = 0.0;
  };
  GridField field(write_grid("faces.grid", g, f), 1.0, V, RHO, G);
  EXPECT_NEAR(field.faceSpeed(), 0.1, 1e-15);
  field.update(2.0);
  EXPECT_NEAR(field.lower().x(), 1.0 + 2.0 * V - 20.0, 1e-12);
  EXPECT_NEAR(field.upper().y(), 6.0, 1e-12);
  EXPECT_EQ(field.nodes(), 12L * 9 * 6);
}

TEST(GridField, ClearErrors)
{
  const Grid g;
  const std::string good = write_grid("good.grid", g, linear);
  EXPECT_NE(error_of(good, 1.5).find("ship speed of 2.5 m/s; this run's ship moves at 1.5 m/s"), std::string::npos)
    << error_of(good, 1.5);
  EXPECT_NE(error_of(::testing::TempDir() + "missing.grid").find("cannot open"), std::string::npos);

  auto edited = [&](const std::string &name, const std::function<std::string(std::string)> &edit) {
    std::ifstream in(good);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << edit(text);
    return error_of(path);
  };
  EXPECT_NE(edited("magic.grid", [](std::string t) { return "x" + t; }).find(":1: first line"), std::string::npos);
  EXPECT_NE(edited("short.grid", [](std::string t) {  // the last 3 rows cut off
              size_t end = t.size() - 1;
              for (int n = 0; n < 3; ++n) end = t.rfind('\n', end - 1);
              return t.substr(0, end + 1);
            }).find("the data end after 645 of 648 rows"), std::string::npos);
  EXPECT_NE(edited("counts.grid", [](std::string t) {
              return t.replace(t.find("counts 12"), 9, "counts 1.5");
            }).find("counts must be whole numbers >= 2"), std::string::npos);
  const std::string partial = edited("partial.grid", [](std::string t) {
    const size_t at = t.find("data\n") + 5;
    return t.replace(at, t.find(' ', at) - at, "nan");
  });
  EXPECT_NE(partial.find(":12: a node without water has nan in all 6 columns"), std::string::npos) << partial;
}

// float32 values of a linear field: exact to float rounding (2^-24 relative)
TEST(GridField, LiveSnapshotSurfaceFromAlpha)
{
  Grid g;
  g.origin.z() = -4.0;  // node layers -4 ... 1: the surface lies inside the grid
  auto eta = [](double x, double y) { return 0.2 + 0.01 * x - 0.02 * y; };
  GridField field(write_snapshot("live.snap", g, linear, eta, 1.25), 0.0, V, RHO, G);
  EXPECT_EQ(field.time(), 1.25);
  EXPECT_EQ(GridField::snapshotTime(::testing::TempDir() + "live.snap"), 1.25);
  field.update(0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-19.9, 1.9), uy(0.1, 11.9), uz(-3.9, -1.1);
  for (int n = 0; n < 100; ++n) {
    const Vec p(ux(rng), uy(rng), uz(rng));
    const FluidSample s = field.sample(p);
    EXPECT_NEAR(s.surface_elevation, eta(p.x(), p.y()), 1e-6) << "eta = z0 + integral of alpha dz at " << p.transpose();
    double exact[6];
    linear(p, exact);  // in the water, below the layer the interface crosses: trilinear, exact
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.velocity[a], exact[a], 1e-6);
    EXPECT_NEAR(s.pressure_gradient.x(), exact[3], 1e-4);
  }
  EXPECT_NEAR(field.sample(Vec(-5.0, -3.0, -2.0)).surface_elevation, eta(-5.0, 3.0), 1e-6) << "mirrored";
  EXPECT_EQ(field.sample(Vec(40.0, 3.0, -2.0)).surface_elevation, 0.0) << "outside: the calm level";
}

TEST(GridField, LiveSnapshotAirTakesTheWaterBelow)
{
  Grid g;
  g.origin.z() = -4.0;  // layers -4 ... 1; eta = 0.3: alpha 0.8 at z = 0 (water), 0 at z = 1 (air)
  auto flat = [](double, double) { return 0.3; };
  GridField field(write_snapshot("air.snap", g, linear, flat, 0.0), 0.0, V, RHO, G);
  field.update(0.0);
  for (double z : {0.5, 0.9, 1.5}) {  // in the air: the layer z = 0, the water just below the surface
    const Vec p(-7.3, 4.4, z);
    double exact[6];
    linear(Vec(p.x(), p.y(), 0.0), exact);
    const FluidSample s = field.sample(p);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.velocity[a], exact[a], 1e-6) << "z = " << z;
    EXPECT_NEAR(s.surface_elevation, 0.3, 1e-6);
  }
  // a column through the hull (a NaN node) has no surface: its neighbours' count
  auto hull = [](int i, int j, int k) { return i == 5 && j == 0 && k == 0; };
  GridField cut(write_snapshot("hull.snap", g, linear, [](double x, double) { return 0.1 * x; }, 0.0, hull),
                0.0, V, RHO, G);
  cut.update(0.0);
  const double x5 = g.origin.x() + 5 * g.spacing.x();
  EXPECT_NEAR(cut.sample(Vec(x5 + 0.5, 0.0, -2.0)).surface_elevation, 0.1 * (x5 + 2.0), 1e-6)
    << "only column i = 6 counts";
  // a point in the air over a hull that rises through the surface (a NaN column) does not take
  // the water under the keel: still water
  auto tall = [](int i, int j, int) { return i == 5 && j == 0; };
  GridField ship(write_snapshot("tall.snap", g, linear, flat, 0.0, tall), 0.0, V, RHO, G);
  ship.update(0.0);
  EXPECT_EQ(ship.sample(Vec(x5, 0.0, 1.5)).velocity.norm(), 0.0);
}

TEST(GridField, LiveSnapshotErrorsAndLoad)
{
  Grid g;
  g.origin.z() = -4.0;
  auto flat = [](double, double) { return 0.0; };
  const std::string good = write_snapshot("good.snap", g, linear, flat, 2.0);
  GridField field(good, 0.0, V, RHO, G);
  Grid other = g;
  other.speed = 1.5;
  try {
    field.load(write_snapshot("slow.snap", other, linear, flat, 2.1));
    ADD_FAILURE() << "a snapshot at another speed was loaded";
  } catch (const std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find("ship speed of 1.5 m/s"), std::string::npos) << e.what();
  }
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = ::testing::TempDir() + "cut.snap";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 28);
  const std::string msg = error_of(cut);
  EXPECT_NE(msg.find("the data end after 18116 of 18144 bytes"), std::string::npos) << msg;
  const std::string v1 = write_grid("v1.grid", g, linear);
  try {
    GridField::snapshotTime(v1);
    ADD_FAILURE() << "a version-1 grid has no time";
  } catch (const std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find("not a live snapshot"), std::string::npos) << e.what();
  }
}

TEST(GridField, SnapshotStates)
{
  const std::string dir = ::testing::TempDir() + "snapshots_states";
  std::remove((dir + "/done").c_str());
  std::remove((dir + "/failed").c_str());
  std::remove(IceFoam::coupling::snapshotPath(dir, 0).c_str());
  EXPECT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  std::string marker;
  EXPECT_EQ(IceFoam::coupling::snapshotPath(dir, 12), dir + "/snapshot_000012.bin");
  EXPECT_EQ(IceFoam::coupling::snapshotState(dir, 0, &marker), SnapshotState::Pending);
  std::ofstream(IceFoam::coupling::snapshotPath(dir, 0)) << "x";
  EXPECT_EQ(IceFoam::coupling::snapshotState(dir, 0, &marker), SnapshotState::Ready);
  std::ofstream(dir + "/done") << "snapshots 1 last_time 0";
  EXPECT_EQ(IceFoam::coupling::snapshotState(dir, 0, &marker), SnapshotState::Ready) << "written before the marker";
  EXPECT_EQ(IceFoam::coupling::snapshotState(dir, 1, &marker), SnapshotState::Done);
  EXPECT_EQ(marker, "snapshots 1 last_time 0");
  std::ofstream(dir + "/failed") << "iceInterFoam exit 1";
  EXPECT_EQ(IceFoam::coupling::snapshotState(dir, 1, &marker), SnapshotState::Failed);
  EXPECT_EQ(marker, "iceInterFoam exit 1");
}
