#include "nodes/stages/face_model/procedural_face.h"

#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

namespace furrow {
namespace {

// Canonical face coordinates (cm): x across (+x is the subject's left),
// y up, the face looks along +z. The UV square maps onto this rectangle.
constexpr double kX0 = -8.0, kX1 = 8.0, kY0 = -11.0, kY1 = 10.0;

enum Param {
  FaceWidth, FaceLength, EyeSpacing, EyeHeight, NoseLength, MouthWidth, MouthHeight, JawWidth, ChinLength,
  ForeheadHeight, SideCurvature, ForeheadSlope, BrowRidge, BrowHeight, TempleDepth, EyeSocketDepth, EyeSize,
  NoseRootHeight, NoseProtrusion, NoseBridgeWidth, NoseTipWidth, AlarWidth, CheekboneProminence, CheekboneWidth,
  CheekboneHeight, CheekFullness, NasolabialDepth, Prognathism, UpperLip, LowerLip, Philtrum, Mentolabial,
  ChinProtrusion, ChinWidth, JawDepth, FaceDepth, Asymmetry, kParamCount
};

const std::vector<std::string> kParamNames = {
    "face_width", "face_length", "eye_spacing", "eye_height", "nose_length", "mouth_width", "mouth_height",
    "jaw_width", "chin_length", "forehead_height", "side_curvature", "forehead_slope", "brow_ridge", "brow_height",
    "temple_depth", "eye_socket_depth", "eye_size", "nose_root_height", "nose_protrusion", "nose_bridge_width",
    "nose_tip_width", "alar_width", "cheekbone_prominence", "cheekbone_width", "cheekbone_height", "cheek_fullness",
    "nasolabial_depth", "prognathism", "upper_lip", "lower_lip", "philtrum", "mentolabial", "chin_protrusion",
    "chin_width", "jaw_depth", "face_depth", "asymmetry"};

using Params = std::array<double, kParamCount>;

double gauss(double t, double s) { return std::exp(-0.5 * (t / s) * (t / s)); }
double gauss2(double x, double y, double sx, double sy) { return gauss(x, sx) * gauss(y, sy); }
// Smooth 0→1 as t goes from a to b (either order).
double ramp(double t, double a, double b) {
  double s = std::clamp((t - a) / (b - a), 0.0, 1.0);
  return s * s * (3 - 2 * s);
}
double softplus(double t) { return std::log1p(std::exp(2 * t)) / 2; }

// Slits: eyes and mouth, in canonical coordinates.
struct Slit {
  double cx, cy, hx, hy;
  bool contains(double x, double y) const {
    const double u = (x - cx) / hx, v = (y - cy) / hy;
    return u * u + v * v < 1;
  }
};
constexpr double kEyeX = 3.2, kEyeY = 2.0, kEyeHalfWidth = 1.35, kEyeHalfHeight = 0.28;
constexpr double kMouthY = -5.2, kMouthHalfWidth = 2.3, kMouthHalfHeight = 0.12;

// An eye opening: an almond, pointed at the corners, the upper lid arched
// higher than the lower.
struct Almond {
  double cx, cy, half_width, upper, lower;
  bool contains(double x, double y) const {
    const double u = (x - cx) / half_width;
    if (std::abs(u) >= 1) return false;
    const double v = y - cy, h = v >= 0 ? upper * std::pow(1 - u * u, 0.75) : lower * std::pow(1 - u * u, 0.9);
    return std::abs(v) < h;
  }
};

// The eye openings and the mouth's, each at least a grid cell (dy) tall so
// that a coarse grid still opens them.
std::vector<Almond> eye_openings(double dy) {
  const double scale = std::max(1.0, 1.2 * dy / (2 * kEyeHalfHeight));
  const double upper = 1.15 * kEyeHalfHeight * scale, lower = 0.85 * kEyeHalfHeight * scale;
  return {{-kEyeX, kEyeY, kEyeHalfWidth, upper, lower}, {kEyeX, kEyeY, kEyeHalfWidth, upper, lower}};
}
Slit mouth_slit(double dy) { return {0, kMouthY, kMouthHalfWidth, std::max(kMouthHalfHeight, 0.6 * dy)}; }

// Outline of the face: a superellipse, narrower toward the jaw; its top is
// the hairline, a fixed boundary.
double outline_value(double x, double y) {
  const double b = y >= 0 ? 10.0 : 11.0;
  const double a = y >= 0 ? 7.4 : 7.4 * (1 - 0.25 * (-y / 11.0));
  return std::pow(std::abs(x / a), 2.2) + std::pow(std::abs(y / b), 2.2);
}
Eigen::Vector2d outline_point(double phi) {
  const double s = std::sin(phi), c = std::cos(phi), e = 2.0 / 2.2;
  const double y = (s >= 0 ? 10.0 : -11.0) * std::pow(std::abs(s), e);
  const double a = y >= 0 ? 7.4 : 7.4 * (1 - 0.25 * (-y / 11.0));
  return {(c >= 0 ? a : -a) * std::pow(std::abs(c), e), y};
}

double sigmoid(double t) { return 1 / (1 + std::exp(-t)); }

// The lids: a rounded margin around each almond opening (the upper thicker)
// and the fold above the upper lid. `ax` is |x|.
double eyelids(double ax, double y) {
  const double u = (ax - kEyeX) / kEyeHalfWidth, v = y - kEyeY;
  if (std::abs(u) > 1.6 || std::abs(v) > 1.5) return 0;
  const double w = std::max(0.0, 1 - u * u);
  const double h = v >= 0 ? 1.15 * kEyeHalfHeight * std::pow(w, 0.75) : 0.85 * kEyeHalfHeight * std::pow(w, 0.9);
  const double outside = std::abs(u) < 1 ? std::abs(v) - h : std::hypot((std::abs(u) - 1) * kEyeHalfWidth, v);
  const double margin = (v >= 0 ? 0.12 : 0.07) * gauss(outside - 0.12, 0.11);
  const double fold = v > 0 ? -0.06 * gauss(v - h - 0.5, 0.12) * std::pow(w, 0.5) : 0.0;
  return margin + fold;
}

// The lips' red: raised between the mouth line and a vermilion border (a
// cupid's bow above, a fuller curve below), with a soft edge.
double lip_volume(double x, double y) {
  const double half = kMouthHalfWidth + 0.1;
  if (std::abs(x) >= half || std::abs(y - kMouthY) > 1.4) return 0;
  const double t = 1 - (x / half) * (x / half);
  const double upper = kMouthY + 0.55 * std::pow(t, 0.6) + 0.08 * gauss(std::abs(x) - 0.45, 0.25) - 0.06 * gauss(x, 0.15);
  const double lower = kMouthY - 0.72 * std::pow(t, 0.7);
  const double inside = y >= kMouthY ? sigmoid((upper - y) / 0.06) : sigmoid((y - lower) / 0.06);
  return 0.16 * std::pow(t, 0.3) * inside;
}

// Height of the neutral surface at canonical (x, y) for identity params p.
double height(double x, double y, const Params& p) {
  const double ax = std::abs(x);
  const double radius = 6.5 * (1 + 0.08 * p[SideCurvature]);
  double base = -x * x / (2 * radius) - y * y / 60.0;
  base -= (0.05 + 0.02 * p[ForeheadSlope]) * std::pow(softplus(y - 4.0), 2);
  double f = 0;
  const double brow_y = 3.7 + 0.2 * p[BrowHeight];
  f += (0.45 + 0.15 * p[BrowRidge]) * gauss(y - brow_y, 0.7) / (1 + std::pow(x / 5.5, 8));
  f -= (0.4 + 0.2 * p[TempleDepth]) * gauss2(ax - 6.2, y - 3.5, 0.9, 2.5);
  f -= (1.1 + 0.2 * p[EyeSocketDepth]) * gauss2(ax - kEyeX, y - kEyeY, 1.5, 1.05);
  f += 0.75 * gauss2(ax - kEyeX, y - kEyeY, 0.95 * (1 + 0.08 * p[EyeSize]), 0.6);
  // Nose: a ridge from the root (y = 3) to the tip (y = -2.2), widening.
  {
    const double root = 0.5 + 0.15 * p[NoseRootHeight], tip = 2.2 + 0.3 * p[NoseProtrusion];
    const double wroot = 0.55 + 0.05 * p[NoseBridgeWidth], wtip = 0.95 + 0.1 * p[NoseTipWidth];
    double prot, w;
    if (y > 3.0) {
      prot = root * gauss(y - 3.0, 0.5), w = wroot;
    } else if (y < -2.2) {
      prot = tip * gauss(y + 2.2, 0.42), w = wtip;
    } else {
      const double s = std::pow((3.0 - y) / 5.2, 1.3);
      prot = root + (tip - root) * s, w = wroot + (wtip - wroot) * s;
    }
    f += prot * gauss(x, w);
    f += 0.25 * gauss2(x, y + 2.0, 0.6, 0.5);
    const double alar = 0.55 + 0.1 * p[AlarWidth];
    f += alar * gauss2(ax - (1.25 + 0.12 * p[AlarWidth]), y + 2.55, 0.45, 0.45);
  }
  f += (0.5 + 0.2 * p[CheekboneProminence]) *
       gauss2(ax - (4.6 + 0.2 * p[CheekboneWidth]), y - (0.4 + 0.2 * p[CheekboneHeight]), 1.3, 0.9);
  f += (0.8 + 0.3 * p[CheekFullness]) * gauss2(ax - 3.9, y + 1.6, 1.7, 1.6);
  {  // Nasolabial groove: along the segment from beside the nose to past the mouth corner.
    const Eigen::Vector2d a(1.4, -2.6), b(2.9, -5.8), q(ax, y);
    const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    f -= (0.12 + 0.05 * p[NasolabialDepth]) * gauss((q - (a + t * (b - a))).norm(), 0.35);
  }
  f += (0.6 + 0.2 * p[Prognathism]) * gauss2(x, y + 5.0, 2.6, 1.8);
  f += eyelids(ax, y) + lip_volume(x, y);
  f += (0.35 + 0.12 * p[UpperLip]) * gauss2(x, y + 4.85, 1.9, 0.38);
  f += (0.38 + 0.12 * p[LowerLip]) * gauss2(x, y + 5.6, 1.6, 0.42);
  f -= (0.08 + 0.03 * p[Philtrum]) * gauss2(x, y + 3.9, 0.22, 0.5);
  f -= (0.25 + 0.1 * p[Mentolabial]) * gauss2(x, y + 6.6, 1.6, 0.45);
  f += (0.65 + 0.2 * p[ChinProtrusion]) * gauss2(x, y + 8.6, 1.5 * (1 + 0.1 * p[ChinWidth]), 1.1);
  f -= (0.6 + 0.2 * p[JawDepth]) * (x * x / 50.0) * ramp(y, -3, -9);
  f += 0.08 * p[Asymmetry] * (x / 8.0) * gauss(y, 6.0);
  return base + f * (1 + 0.05 * p[FaceDepth]);
}

// The surface point of canonical (x, y): positional parameters warp x and y,
// shape parameters change the height.
Eigen::Vector3d surface_point(double x, double y, const Params& p) {
  const double ax = std::abs(x);
  double X = x * (1 + 0.06 * p[FaceWidth]), Y = y * (1 + 0.05 * p[FaceLength]);
  const double eye_region = gauss(y - kEyeY, 1.6) * gauss(ax - kEyeX, 2.2);
  X += 0.25 * p[EyeSpacing] * std::tanh(x) * eye_region;
  Y += 0.2 * p[EyeHeight] * eye_region;
  Y -= 0.35 * p[NoseLength] * gauss(x, 1.5) * gauss(y + 1.5, 1.5);
  const double mouth_region = gauss(y - kMouthY, 1.0);
  X += 0.3 * p[MouthWidth] * std::tanh(x) * mouth_region * gauss(ax - kMouthHalfWidth, 1.2);
  Y += 0.3 * p[MouthHeight] * gauss(y - kMouthY, 1.5) * gauss(x, 3.0);
  X += 0.4 * p[JawWidth] * (x / 7.0) * ramp(y, -2, -8);
  Y -= 0.3 * p[ChinLength] * ramp(y, -6, -10);
  Y += 0.4 * p[ForeheadHeight] * ramp(y, 4, 9);
  return {X, Y, height(x, y, p)};
}

// --- expressions: displacement fields over canonical coordinates ---------

// A Gaussian-weighted translation with a different spread on each side of
// its centre (minus side, plus side), so e.g. a brow can pull hard below and
// fade slowly toward the hairline.
struct Mover {
  double cx, cy, sx_minus, sx_plus, sy_minus, sy_plus;
  Eigen::Vector3d d;
  double weight(double x, double y) const {
    return gauss(x - cx, x < cx ? sx_minus : sx_plus) * gauss(y - cy, y < cy ? sy_minus : sy_plus);
  }
};

// A mover written for the subject's left side (+x), mirrored for the right.
Mover mirrored(Mover m) {
  m.cx = -m.cx;
  std::swap(m.sx_minus, m.sx_plus);
  m.d.x() = -m.d.x();
  return m;
}

struct ExpressionDef {
  std::string name;
  std::function<Eigen::Vector3d(const Eigen::Vector3d& canonical_point)> field;
};

std::function<Eigen::Vector3d(const Eigen::Vector3d&)> movers_field(std::vector<Mover> movers) {
  return [movers](const Eigen::Vector3d& q) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (const Mover& m : movers) d += m.weight(q.x(), q.y()) * m.d;
    return d;
  };
}

std::vector<ExpressionDef> expression_definitions() {
  using V = Eigen::Vector3d;
  // Sided expressions, written for the left (+x); the right is the mirror.
  const std::vector<std::pair<std::string, std::vector<Mover>>> sided = {
      {"browInnerUp", {{1.5, 3.7, 1.4, 1.6, 0.9, 2.2, V(0.05, 0.55, 0.05)}}},
      {"browOuterUp", {{4.0, 3.5, 1.6, 1.5, 0.9, 2.2, V(0.0, 0.5, 0.0)}}},
      {"browDown", {{1.6, 3.4, 1.1, 1.8, 1.2, 1.6, V(-0.32, -0.3, -0.05)}}},
      {"eyeSquint",
       {{kEyeX, 1.5, 1.3, 1.3, 0.6, 0.6, V(0, 0.22, 0.05)},
        {5.4, 1.9, 1.2, 1.0, 1.0, 1.0, V(-0.3, 0.05, 0)},
        {kEyeX, 2.5, 1.2, 1.2, 0.3, 0.8, V(0, -0.1, 0)}}},
      {"eyeBlink", {{kEyeX, 2.45, 1.2, 1.2, 0.35, 0.6, V(0, -0.45, 0.08)}}},
      {"eyeWide", {{kEyeX, 2.5, 1.2, 1.2, 0.4, 0.8, V(0, 0.25, 0)}}},
      {"cheekSquint", {{3.9, 0.2, 1.5, 1.5, 1.2, 1.0, V(0, 0.35, 0.15)}}},
      {"mouthSmile",
       {{kMouthHalfWidth + 0.1, kMouthY, 1.0, 1.2, 0.8, 1.0, V(0.45, 0.55, -0.1)},
        {3.1, -2.8, 1.3, 1.5, 1.3, 1.3, V(0.1, 0.35, 0.3)}}},
      {"mouthFrown", {{kMouthHalfWidth + 0.1, kMouthY - 0.1, 1.0, 1.2, 1.0, 0.8, V(0.05, -0.4, 0)}}},
      {"noseSneer",
       {{1.2, -2.0, 0.6, 0.9, 0.7, 0.6, V(0.05, 0.35, 0.05)}, {0.9, -4.6, 0.8, 0.8, 0.3, 0.5, V(0, 0.15, 0)}}},
      {"mouthPress",
       {{1.0, -4.9, 1.2, 1.2, 0.3, 0.5, V(0, -0.08, -0.08)}, {1.0, -5.6, 1.2, 1.2, 0.5, 0.3, V(0, 0.1, -0.05)}}},
      {"mouthStretch", {{kMouthHalfWidth + 0.1, kMouthY, 1.3, 1.5, 1.2, 1.0, V(0.35, -0.2, -0.05)}}},
  };
  std::vector<ExpressionDef> defs;
  for (const auto& [name, movers] : sided) {
    std::vector<Mover> right;
    for (const Mover& m : movers) right.push_back(mirrored(m));
    defs.push_back({name + "_L", movers_field(movers)});
    defs.push_back({name + "_R", movers_field(right)});
  }
  // The jaw rotates about a hinge behind the face; the lower face follows.
  defs.push_back({"jawOpen", [](const Eigen::Vector3d& q) {
                    // Below the mouth slit the jaw moves fully; beside the mouth
                    // corners the transition widens so the cheeks stretch smoothly.
                    const double top = kMouthY + 0.1;
                    const double width = 0.35 + 1.2 * std::max(0.0, std::abs(q.x()) - 1.6);
                    const double w = ramp(q.y(), top, top - width) * (1 - ramp(std::abs(q.x()), 5.5, 7.5));
                    const double angle = 0.2 * w;
                    const Eigen::Vector3d hinge(q.x(), 1.0, -6.0);
                    const Eigen::Vector3d r = q - hinge;
                    const double c = std::cos(angle), s = std::sin(angle);
                    // Rotation about the x axis, chin moving down and back.
                    const Eigen::Vector3d rotated(r.x(), c * r.y() - s * r.z(), s * r.y() + c * r.z());
                    return Eigen::Vector3d(hinge + rotated - q);
                  }});
  defs.push_back({"mouthPucker", [](const Eigen::Vector3d& q) {
                    const double g = gauss2(q.x(), q.y() - kMouthY, 2.2, 1.0);
                    return Eigen::Vector3d(-0.35 * q.x() / kMouthHalfWidth * g, -0.1 * (q.y() - kMouthY) * g, 0.45 * g);
                  }});
  defs.push_back({"mouthFunnel", movers_field({{0, kMouthY + 0.35, 1.8, 1.8, 0.3, 0.5, V(0, 0.15, 0.3)},
                                               {0, kMouthY - 0.4, 1.6, 1.6, 0.5, 0.3, V(0, -0.2, 0.3)}})});
  defs.push_back({"mouthShrugUpper", movers_field({{0, -4.8, 1.8, 1.8, 0.4, 0.7, V(0, 0.15, 0.05)}})});
  defs.push_back({"mouthShrugLower", movers_field({{0, -6.5, 1.8, 1.8, 1.5, 1.0, V(0, 0.35, 0.1)}})});
  defs.push_back({"cheekPuff", movers_field({{3.4, -3.5, 1.4, 1.4, 1.2, 1.2, V(0.25, 0, 0.5)},
                                             {-3.4, -3.5, 1.4, 1.4, 1.2, 1.2, V(-0.25, 0, 0.5)}})});
  return defs;
}

// The 68 iBUG landmarks in canonical coordinates (right = -x side first).
std::vector<Eigen::Vector2d> canonical_landmarks() {
  std::vector<Eigen::Vector2d> l;
  const double phi0 = M_PI - 0.182, phi1 = 2 * M_PI + 0.182;  // jaw from right ear to left ear, via the chin
  for (int i = 0; i < 17; ++i) l.push_back(0.97 * outline_point(phi0 + (phi1 - phi0) * i / 16.0));
  const double brow_x[5] = {-5.2, -4.3, -3.3, -2.3, -1.3}, brow_y[5] = {3.55, 3.95, 4.1, 4.0, 3.8};
  for (int i = 0; i < 5; ++i) l.push_back({brow_x[i], brow_y[i]});
  for (int i = 4; i >= 0; --i) l.push_back({-brow_x[i], brow_y[i]});
  for (double y : {2.6, 1.0, -0.6, -2.2}) l.push_back({0, y});
  for (int i = -2; i <= 2; ++i) l.push_back({0.55 * i, -2.95 - 0.08 * (2 - std::abs(i))});
  // Eyes in iBUG order: outer/inner corner first as seen in the image
  // (left to right), then the upper lid, the other corner, the lower lid.
  auto eye = [&](double c) {
    const double h = kEyeHalfWidth, up = kEyeY + kEyeHalfHeight, dn = kEyeY - kEyeHalfHeight;
    for (const Eigen::Vector2d& q : {Eigen::Vector2d(c - h, kEyeY), Eigen::Vector2d(c - h / 3, up),
                                     Eigen::Vector2d(c + h / 3, up), Eigen::Vector2d(c + h, kEyeY),
                                     Eigen::Vector2d(c + h / 3, dn), Eigen::Vector2d(c - h / 3, dn)})
      l.push_back(q);
  };
  eye(-kEyeX), eye(kEyeX);
  const double m = kMouthHalfWidth, my = kMouthY;
  const std::vector<Eigen::Vector2d> outer = {{-m, my},          {-1.6, my + 0.45}, {-0.6, my + 0.65}, {0, my + 0.55},
                                              {0.6, my + 0.65},  {1.6, my + 0.45},  {m, my},           {1.6, my - 0.6},
                                              {0.6, my - 0.85},  {0, my - 0.9},     {-0.6, my - 0.85}, {-1.6, my - 0.6}};
  const std::vector<Eigen::Vector2d> inner = {{-m + 0.2, my}, {-1.0, my + 0.15}, {0, my + 0.15}, {1.0, my + 0.15},
                                              {m - 0.2, my},  {1.0, my - 0.15},  {0, my - 0.15}, {-1.0, my - 0.15}};
  for (auto& q : outer) l.push_back(q);
  for (auto& q : inner) l.push_back(q);
  return l;
}

// The face's grid: rows × cols points over the canonical rectangle.
struct FaceGrid {
  int rows = 0, cols = 0;
  double dx = 0, dy = 0;
  double x(int c) const { return kX0 + c * dx; }
  double y(int r) const { return kY0 + r * dy; }
};

// Cells (quads between grid points) that belong to the face: inside the
// outline and outside the slits (a slit at least one cell tall), without
// bow ties.
std::vector<uint8_t> face_cells(const FaceGrid& g) {
  const std::vector<Almond> eyes = eye_openings(g.dy);
  const Slit mouth = mouth_slit(g.dy);
  std::vector<uint8_t> keep(size_t(g.rows - 1) * size_t(g.cols - 1));
  auto cell = [&](int r, int c) -> uint8_t& { return keep[size_t(r) * size_t(g.cols - 1) + size_t(c)]; };
  for (int r = 0; r + 1 < g.rows; ++r)
    for (int c = 0; c + 1 < g.cols; ++c) {
      bool inside = true;
      for (int k = 0; k < 4; ++k) inside = inside && outline_value(g.x(c + (k & 1)), g.y(r + (k >> 1))) <= 1.0;
      const double cx = g.x(c) + g.dx / 2, cy = g.y(r) + g.dy / 2;
      for (const Almond& e : eyes) inside = inside && !e.contains(cx, cy);
      inside = inside && !mouth.contains(cx, cy);
      cell(r, c) = inside;
    }
  // A grid point whose kept cells are only a diagonal pair would make a
  // non-manifold "bow tie"; drop one of the pair until none is left.
  for (bool changed = true; changed;) {
    changed = false;
    for (int r = 1; r + 1 < g.rows; ++r)
      for (int c = 1; c + 1 < g.cols; ++c) {
        uint8_t& a = cell(r - 1, c - 1);
        uint8_t& b = cell(r - 1, c);
        uint8_t& d = cell(r, c - 1);
        uint8_t& e = cell(r, c);
        if (a && e && !b && !d) a = 0, changed = true;
        if (b && d && !a && !e) b = 0, changed = true;
      }
  }
  return keep;
}

// The grid's boundary is a staircase of cell edges; its vertices go onto
// the curves the cells were cut by, so the face's outline, its eye openings
// and its mouth are smooth at any resolution. Eyes: almond openings
// (pointed corners, the upper lid arched higher than the lower), the cells
// removed as the slits say. Each boundary vertex moves along the ray from
// its curve's centre (every curve is star-shaped about it) to where the
// ray leaves the curve, slides along it toward its neighbours' midpoint
// (even spacing, no slivers), and goes back where a move would fold or
// squash a triangle. 108 rows: every outline vertex on the curve, the
// smallest triangle 8% of a grid triangle's area.

// Where the ray from c through q leaves the region `inside` (bisection; q
// itself when the ray never leaves within twice q's distance).
template <class Inside>
Eigen::Vector2d onto_curve(const Eigen::Vector2d& c, const Eigen::Vector2d& q, const Inside& inside) {
  const Eigen::Vector2d d = q - c;
  double lo = 0.05, hi = 2.0;
  if (!inside(c + lo * d) || inside(c + hi * d)) return q;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (inside(c + mid * d) ? lo : hi) = mid;
  }
  return c + 0.5 * (lo + hi) * d;
}

double signed_area(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

void smooth_boundaries(const FaceGrid& g, const std::vector<std::array<int, 3>>& triangles, std::vector<Eigen::Vector2d>& canonical) {
  std::map<std::pair<int, int>, int> edge_uses;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) ++edge_uses[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  // Each boundary vertex's two neighbours along its loop.
  std::vector<std::vector<int>> along(canonical.size());
  for (const auto& [e, n] : edge_uses)
    if (n == 1) along[size_t(e.first)].push_back(e.second), along[size_t(e.second)].push_back(e.first);
  // Which curve a boundary vertex belongs to: an eye's, the mouth's or the outline.
  const std::vector<Almond> eyes = eye_openings(g.dy);
  const Slit mouth = mouth_slit(g.dy);
  auto project = [&](const Eigen::Vector2d& q) -> Eigen::Vector2d {
    for (const Almond& eye : eyes)
      if (std::abs(q.x() - eye.cx) < eye.half_width + 2 * g.dx && std::abs(q.y() - eye.cy) < eye.upper + 2 * g.dy)
        return onto_curve({eye.cx, eye.cy}, q, [&](const Eigen::Vector2d& p) { return eye.contains(p.x(), p.y()); });
    if (std::abs(q.x()) < mouth.hx + 2 * g.dx && std::abs(q.y() - mouth.cy) < mouth.hy + 2 * g.dy)
      return onto_curve({mouth.cx, mouth.cy}, q, [&](const Eigen::Vector2d& p) { return mouth.contains(p.x(), p.y()); });
    return onto_curve({0, 0}, q, [](const Eigen::Vector2d& p) { return outline_value(p.x(), p.y()) <= 1.0; });
  };
  const std::vector<Eigen::Vector2d> original = canonical;
  const double reach = 1.5 * std::hypot(g.dx, g.dy);
  auto settle = [&](size_t v, const Eigen::Vector2d& q) {
    const Eigen::Vector2d to = project(q);
    if ((to - original[v]).norm() <= reach) canonical[v] = to;
  };
  for (size_t v = 0; v < canonical.size(); ++v)
    if (along[v].size() == 2) settle(v, canonical[v]);
  // The staircase's inner and outer corners land unevenly on the curve;
  // a few rounds of sliding each toward its neighbours' midpoint along the
  // curve spread them out, so no triangle at the edge is a sliver.
  for (int round = 0; round < 4; ++round) {
    const std::vector<Eigen::Vector2d> now = canonical;
    for (size_t v = 0; v < canonical.size(); ++v)
      if (along[v].size() == 2)
        settle(v, 0.5 * now[v] + 0.25 * (now[size_t(along[v][0])] + now[size_t(along[v][1])]));
  }
  // Undo the moves that fold or squash a triangle (the one of its vertices
  // that moved furthest first), until none does.
  const double cell_area = 0.5 * g.dx * g.dy;
  for (bool undone = true; undone;) {
    undone = false;
    for (const auto& t : triangles) {
      const double before = signed_area(original[size_t(t[0])], original[size_t(t[1])], original[size_t(t[2])]);
      const double after = signed_area(canonical[size_t(t[0])], canonical[size_t(t[1])], canonical[size_t(t[2])]);
      if (after * before > 0 && std::abs(after) >= 0.05 * cell_area) continue;
      int furthest = -1;
      double moved = 0;
      for (int v : t)
        if ((canonical[size_t(v)] - original[size_t(v)]).norm() > moved) moved = (canonical[size_t(v)] - original[size_t(v)]).norm(), furthest = v;
      if (furthest < 0) continue;
      canonical[size_t(furthest)] = original[size_t(furthest)];
      undone = true;
    }
  }
}

// The kept cells as triangles (alternating diagonals) over the grid points
// they use, numbered in order of first use; `canonical` gets those points.
std::vector<std::array<int, 3>> grid_triangles(const FaceGrid& g, const std::vector<uint8_t>& keep,
                                               std::vector<Eigen::Vector2d>& canonical) {
  std::vector<int> vertex_of(size_t(g.rows) * size_t(g.cols), -1);
  auto vertex = [&](const std::pair<int, int>& rc) {
    int& v = vertex_of[size_t(rc.first) * size_t(g.cols) + size_t(rc.second)];
    if (v < 0) {
      v = int(canonical.size());
      canonical.emplace_back(g.x(rc.second), g.y(rc.first));
    }
    return v;
  };
  std::vector<std::array<std::pair<int, int>, 3>> triangle_grid;
  for (int r = 0; r + 1 < g.rows; ++r)
    for (int c = 0; c + 1 < g.cols; ++c) {
      if (!keep[size_t(r) * size_t(g.cols - 1) + size_t(c)]) continue;
      // Alternate the diagonal so the triangulation has no preferred
      // direction, except at an outer corner of the boundary's staircase:
      // there the diagonal runs through the corner, which would otherwise
      // make a triangle of three boundary vertices that the smooth curve
      // flattens into a sliver.
      auto kept = [&](int rr, int cc) {
        return rr >= 0 && cc >= 0 && rr + 1 < g.rows && cc + 1 < g.cols && keep[size_t(rr) * size_t(g.cols - 1) + size_t(cc)];
      };
      const bool below = kept(r - 1, c), above = kept(r + 1, c), left = kept(r, c - 1), right = kept(r, c + 1);
      const bool exposed00 = !below && !left, exposed11 = !above && !right, exposed01 = !below && !right, exposed10 = !above && !left;
      bool flip = (r + c) % 2;
      if (int(exposed00) + int(exposed11) + int(exposed01) + int(exposed10) == 1) flip = exposed01 || exposed10;
      const std::pair<int, int> p00{r, c}, p01{r, c + 1}, p10{r + 1, c}, p11{r + 1, c + 1};
      if (!flip) {
        triangle_grid.push_back({p00, p01, p11});
        triangle_grid.push_back({p00, p11, p10});
      } else {
        triangle_grid.push_back({p00, p01, p10});
        triangle_grid.push_back({p01, p11, p10});
      }
    }
  std::vector<std::array<int, 3>> triangles;
  for (auto& t : triangle_grid) triangles.push_back({vertex(t[0]), vertex(t[1]), vertex(t[2])});
  return triangles;
}

// The neutral surface over the canonical points, with UVs from the canonical rectangle.
void build_neutral_mesh(TriMesh& mesh, const std::vector<Eigen::Vector2d>& canonical, const std::vector<std::array<int, 3>>& triangles) {
  const Params neutral_params{};
  for (auto& q : canonical) {
    Eigen::Vector3d p = surface_point(q.x(), q.y(), neutral_params);
    mesh.add_vertex(TriMesh::Point(p.x(), p.y(), p.z()));
  }
  mesh.request_halfedge_texcoords2D();
  for (auto& t : triangles) {
    auto f = mesh.add_face(TriMesh::VertexHandle(t[0]), TriMesh::VertexHandle(t[1]), TriMesh::VertexHandle(t[2]));
    if (!f.is_valid()) throw std::logic_error("procedural face: could not add a triangle (non-manifold grid)");
    for (auto h : mesh.fh_range(f)) {
      const Eigen::Vector2d& q = canonical[size_t(mesh.to_vertex_handle(h).idx())];
      mesh.set_texcoord2D(h, TriMesh::TexCoord2D((q.x() - kX0) / (kX1 - kX0), (q.y() - kY0) / (kY1 - kY0)));
    }
  }
}

// Identity modes: central differences of the surface in each parameter;
// one unit of weight is one standard deviation of that trait. Expression
// deltas: each expression's field at the neutral's points.
void add_modes(FaceModel& model, const std::vector<Eigen::Vector2d>& canonical) {
  const Eigen::Index n = Eigen::Index(canonical.size());
  model.identity_modes.resize(3 * n, kParamCount);
  model.identity_names = kParamNames;
  for (int k = 0; k < kParamCount; ++k) {
    Params plus{}, minus{};
    plus[size_t(k)] = 0.5, minus[size_t(k)] = -0.5;
    for (Eigen::Index v = 0; v < n; ++v) {
      const auto& q = canonical[size_t(v)];
      model.identity_modes.col(k).segment<3>(3 * v) = surface_point(q.x(), q.y(), plus) - surface_point(q.x(), q.y(), minus);
    }
  }
  const auto defs = expression_definitions();
  model.expression_deltas.resize(3 * n, Eigen::Index(defs.size()));
  for (size_t e = 0; e < defs.size(); ++e) {
    model.expression_names.push_back(defs[e].name);
    for (Eigen::Index v = 0; v < n; ++v) {
      auto p = model.neutral.point(TriMesh::VertexHandle(int(v)));
      const Eigen::Vector3d q(canonical[size_t(v)].x(), canonical[size_t(v)].y(), p[2]);
      model.expression_deltas.col(Eigen::Index(e)).segment<3>(3 * v) = defs[e].field(q);
    }
  }
}

// Landmarks: the vertex nearest to each canonical landmark position.
std::vector<int> nearest_landmarks(const std::vector<Eigen::Vector2d>& canonical) {
  std::vector<int> out;
  for (const Eigen::Vector2d& l : canonical_landmarks()) {
    int best = 0;
    double best_d = 1e300;
    for (size_t v = 0; v < canonical.size(); ++v) {
      const double d = (canonical[v] - l).squaredNorm();
      if (d < best_d) best_d = d, best = int(v);
    }
    out.push_back(best);
  }
  return out;
}

}  // namespace

FaceModel make_procedural_face(const ProceduralFaceOptions& options) {
  if (options.rows < 24 || options.rows > 2000)
    throw std::invalid_argument("procedural face: rows must be between 24 and 2000, not " + std::to_string(options.rows));
  FaceGrid g;
  g.rows = options.rows;
  g.cols = int(std::lround(g.rows * (kX1 - kX0) / (kY1 - kY0)));
  g.dx = (kX1 - kX0) / (g.cols - 1), g.dy = (kY1 - kY0) / (g.rows - 1);
  std::vector<Eigen::Vector2d> canonical;
  const auto triangles = grid_triangles(g, face_cells(g), canonical);
  smooth_boundaries(g, triangles, canonical);
  FaceModel model;
  model.name = "procedural";
  model.units = "cm";
  build_neutral_mesh(model.neutral, canonical, triangles);
  add_modes(model, canonical);
  model.landmarks = nearest_landmarks(canonical);
  model.identity_sigma = 1.0;
  model.check();
  return model;
}

}  // namespace furrow
