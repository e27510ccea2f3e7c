#pragma once
// How real a face's wrinkles look, measured the way captured detail is:
// the displacement resampled onto a frontal grid of the face's rest shape at
// about 1 mm per texel (the landmark frame of face_regions.h, so it means
// the same on any topology), band-passed (the grid minus its Gaussian blur
// of `band_sigma_mm`: what is left is detail, not shape), then per named
// region: the RMS depth; on the forehead also the lines' spacing (the first
// peak of the vertical autocorrelation) and their regularity (the
// correlation of the map with itself shifted `shift_mm` along the lines:
// 1 for straight even lines, real foreheads 0.29 ± 0.17).
//
//   WrinkleRealism r = measure_wrinkle_realism(F, rest, landmarks, displacement, 10.0);  // cm -> mm
//   r.region_rms_mm["glabella"], r.forehead_spacing_mm, r.forehead_regularity
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

namespace furrow {

struct RealismOptions {
  double texel_mm = 1.0;       // grid spacing
  double band_sigma_mm = 4.0;  // detail is what a blur of this size removes
  double shift_mm = 10.0;      // along-the-line shift of the regularity measure
  double min_spacing_mm = 3.0, max_spacing_mm = 25.0;  // where the spacing's peak is looked for
};

struct WrinkleRealism {
  std::map<std::string, double> region_rms_mm;  // every region of region_names()
  double face_rms_mm = 0;                       // over the whole grid
  // NaN where the forehead has no lines to measure (its RMS under 0.01 mm).
  double forehead_spacing_mm = 0;
  double forehead_regularity = 0;
};

// F: triangles; rest: the face at rest (V × 3; the grid is made on it);
// displacement: V values in the same units; mm_per_unit: 10 for cm.
// Throws std::invalid_argument on mismatched sizes or missing landmarks.
WrinkleRealism measure_wrinkle_realism(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest, const std::vector<int>& landmarks,
                                       const Eigen::VectorXd& displacement, double mm_per_unit, const RealismOptions& options = {});

}  // namespace furrow
