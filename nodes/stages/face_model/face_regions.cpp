#include "nodes/stages/face_model/face_regions.h"

#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace furrow {
namespace {

// iBUG 68 indices (0-based). "R" is the subject's right (the image's left).
constexpr int kOuterBrowR = 17, kInnerBrowR = 21, kInnerBrowL = 22, kOuterBrowL = 26;
constexpr int kAlarR = 31, kAlarL = 35;
constexpr int kOuterEyeR = 36, kInnerEyeR = 39, kInnerEyeL = 42, kOuterEyeL = 45;
constexpr int kMouthR = 48, kMouthL = 54, kLowerLipBottom = 57, kChin = 8;

double smooth01(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// 1 inside by more than half the band, 0 outside by more, smooth between:
// `inside` is the signed distance into the region (IOD).
double soft_inside(double inside, double band) { return smooth01(inside / band + 0.5); }

// Weight of a box [u0, u1] × [v0, v1] (IOD), soft on every side.
double soft_box(const Eigen::Vector2d& q, double u0, double u1, double v0, double v1, double band) {
  return soft_inside(q.x() - u0, band) * soft_inside(u1 - q.x(), band) * soft_inside(q.y() - v0, band) *
         soft_inside(v1 - q.y(), band);
}

struct LandmarkFrame {
  Eigen::Vector3d origin, x, y;
  double iod = 1;
  Eigen::Vector2d operator()(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin;
    return Eigen::Vector2d(d.dot(x), d.dot(y)) / iod;
  }
};

Eigen::Vector3d mean_of(const Eigen::MatrixX3d& p, const std::vector<int>& l, int first, int last) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int i = first; i <= last; ++i) s += p.row(l[size_t(i)]).transpose();
  return s / double(last - first + 1);
}

LandmarkFrame landmark_frame(const Eigen::MatrixX3d& p, const std::vector<int>& l) {
  const Eigen::Vector3d eye_r = mean_of(p, l, 36, 41), eye_l = mean_of(p, l, 42, 47);
  const Eigen::Vector3d mouth = 0.5 * (p.row(l[kMouthR]) + p.row(l[kMouthL])).transpose();
  LandmarkFrame f;
  f.origin = 0.5 * (eye_r + eye_l);
  f.iod = (eye_l - eye_r).norm();
  if (!(f.iod > 0)) throw std::invalid_argument("face regions: the two eyes' landmarks coincide");
  f.x = (eye_l - eye_r) / f.iod;
  Eigen::Vector3d up = f.origin - mouth;
  up -= up.dot(f.x) * f.x;
  if (!(up.norm() > 0)) throw std::invalid_argument("face regions: the mouth lies on the line through the eyes");
  f.y = up.normalized();
  return f;
}

}  // namespace

int FaceRegions::index(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : int(it - names.begin());
}

const std::vector<std::string>& region_names() {
  static const std::vector<std::string> names = {"forehead",    "glabella",    "crows_feet_L", "crows_feet_R",
                                                 "under_eye_L", "under_eye_R", "nasolabial_L", "nasolabial_R",
                                                 "cheek_L",     "cheek_R",     "chin"};
  return names;
}

void check_region_gains(const std::vector<std::pair<std::string, double>>& gains) {
  const auto& names = region_names();
  for (const auto& [name, gain] : gains) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument("no face region '" + name + "' (the regions: " + known + ")");
    }
    if (!(gain >= 0)) throw std::invalid_argument("region '" + name + "': a gain must be 0 or more, not " + std::to_string(gain));
  }
}

Eigen::VectorXd region_gain_field(const FaceRegions& regions, const std::vector<std::pair<std::string, double>>& gains) {
  check_region_gains(gains);
  Eigen::VectorXd g = Eigen::VectorXd::Ones(regions.weights.rows());
  for (const auto& [name, gain] : gains) g += (gain - 1) * regions.weights.col(regions.index(name));
  return g.cwiseMax(0.0);
}

std::vector<std::pair<std::string, double>> parse_region_gains(const std::vector<std::string>& entries) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& e : entries) {
    const size_t eq = e.find('=');
    char* end = nullptr;
    const double g = eq == std::string::npos ? 0 : std::strtod(e.c_str() + eq + 1, &end);
    if (eq == std::string::npos || eq == 0 || end == e.c_str() + eq + 1 || *end != 0)
      throw std::invalid_argument("param 'gains': '" + e + "' is not region=gain (e.g. forehead=1.5, or {forehead: 1.5})");
    out.emplace_back(e.substr(0, eq), g);
  }
  return out;
}

double distance_to_segment(const Eigen::Vector2d& p, const CreaseLine& line) {
  const Eigen::Vector2d ab = line.to - line.from;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - line.from).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (line.from + t * ab)).norm();
}

FaceRegions face_regions(const Eigen::MatrixX3d& positions, const std::vector<int>& landmarks, double border) {
  if (landmarks.size() < 68)
    throw std::invalid_argument("face regions: need the 68 iBUG landmarks, the face has " + std::to_string(landmarks.size()));
  for (int i = 0; i < 68; ++i)
    if (landmarks[size_t(i)] < 0 || landmarks[size_t(i)] >= positions.rows())
      throw std::invalid_argument("face regions: landmark " + std::to_string(i) + " is " + std::to_string(landmarks[size_t(i)]) +
                                  ", not a vertex of the " + std::to_string(positions.rows()) + "-vertex face");
  const LandmarkFrame frame = landmark_frame(positions, landmarks);
  auto lm = [&](int i) { return frame(positions.row(landmarks[size_t(i)]).transpose()); };
  const double brow_top = std::max({lm(18).y(), lm(19).y(), lm(20).y(), lm(23).y(), lm(24).y(), lm(25).y()});
  const double upper_lid = std::max({lm(37).y(), lm(38).y(), lm(43).y(), lm(44).y()});
  const double lower_lid = std::min({lm(40).y(), lm(41).y(), lm(46).y(), lm(47).y()});
  // Region boxes (IOD), measured on the procedural face, whose landmarks sit
  // where an average adult's do: forehead lines above the brows, glabellar
  // lines between the inner brows, crow's feet beyond the outer eye corners.
  const double forehead_bottom = brow_top + 0.12;
  FaceRegions r;
  r.names = region_names();
  r.iod = frame.iod;
  r.origin = frame.origin;
  r.axes.col(0) = frame.x, r.axes.col(1) = frame.y, r.axes.col(2) = frame.x.cross(frame.y);
  r.border = border;
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;
    const Eigen::Vector2d alar = lm(side == 0 ? kAlarL : kAlarR), corner = lm(side == 0 ? kMouthL : kMouthR);
    r.nasolabial[side].from = alar + Eigen::Vector2d(0.05 * s, 0.05);
    r.nasolabial[side].to = corner + Eigen::Vector2d(0.09 * s, -0.09);
  }
  const Eigen::Index nv = positions.rows();
  r.frame.resize(nv, 2);
  r.weights.setZero(nv, Eigen::Index(r.names.size()));
  const Eigen::Vector2d outer_brow_r = lm(kOuterBrowR), outer_brow_l = lm(kOuterBrowL);
  const Eigen::Vector2d inner_brow_r = lm(kInnerBrowR), inner_brow_l = lm(kInnerBrowL);
  const Eigen::Vector2d outer_eye[2] = {lm(kOuterEyeL), lm(kOuterEyeR)}, inner_eye[2] = {lm(kInnerEyeL), lm(kInnerEyeR)};
  const Eigen::Vector2d alar[2] = {lm(kAlarL), lm(kAlarR)}, corner[2] = {lm(kMouthL), lm(kMouthR)};
  const double chin_bottom = lm(kChin).y(), lower_lip = lm(kLowerLipBottom).y();
  constexpr double kOpen = 1e9;  // a side a region does not bound (the mesh's edge bounds it)
  for (Eigen::Index v = 0; v < nv; ++v) {
    const Eigen::Vector2d q = frame(positions.row(v).transpose());
    r.frame.row(v) = q.transpose();
    auto set = [&](const char* name, double w) { r.weights(v, r.index(name)) = w; };
    set("forehead", soft_box(q, outer_brow_r.x() - 0.05, outer_brow_l.x() + 0.05, forehead_bottom, kOpen, border));
    set("glabella", soft_box(q, inner_brow_r.x() + 0.02, inner_brow_l.x() - 0.02, upper_lid + 0.08, forehead_bottom, border));
    set("chin", soft_box(q, corner[1].x(), corner[0].x(), chin_bottom + 0.05, lower_lip - 0.06, border));
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? 1.0 : -1.0;
      const std::string suffix = side == 0 ? "_L" : "_R";
      // Lateral coordinate: positive away from the midline on this side.
      const Eigen::Vector2d m(s * q.x(), q.y());
      const double oe = s * outer_eye[side].x(), ie = s * inner_eye[side].x(), al = s * alar[side].x();
      set(("crows_feet" + suffix).c_str(), soft_box(m, oe + 0.03, oe + 0.35, -0.25, 0.22, border));
      set(("under_eye" + suffix).c_str(), soft_box(m, ie, oe, lower_lid - 0.33, lower_lid - 0.03, border));
      const double fold = soft_inside(0.12 - distance_to_segment(q, r.nasolabial[side]), border);
      set(("nasolabial" + suffix).c_str(), fold);
      set(("cheek" + suffix).c_str(),
          soft_box(m, al + 0.15, oe + 0.2, corner[side].y(), lower_lid - 0.33, border) * (1 - fold));
    }
  }
  return r;
}

}  // namespace furrow
