#pragma once
// The paper's section 4 data tensor from a linear face model, and how well a
// bilinear model built on it reproduces faces (plain Eigen; no engine).
//
//   FaceTensor t = face_tensor_of(model, identities, {"browInnerUp_L", "jawOpen"});
//   BilinearModel bm = build_bilinear_model(t, 50, 25);
//   BilinearQuality q = bilinear_quality(bm, t);            // energy kept, training RMS
//   q.held_out_rms = held_out_fit_rms(bm, model, t, 6, 1);  // new subjects, fitted
#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "nodes/stages/bilinear/bilinear_model.h"
#include "nodes/stages/face_model/face_model.h"

namespace furrow {

// Every identity row of `identities` (weights of the model's identity modes)
// with the neutral expression and each of `expressions` at weight 1 (all of
// the model's when empty), column i·E + j (j = 0: neutral). Throws
// std::invalid_argument naming an expression the model lacks. `on_identity`
// (identity index) is called before each identity's faces, for progress and
// cancellation.
FaceTensor face_tensor_of(const FaceModel& model, const Eigen::MatrixXd& identities, const std::vector<std::string>& expressions,
                          const std::function<void(int)>& on_identity = {});

struct BilinearQuality {
  int k_id = 0, k_exp = 0;
  double id_energy_kept = 0, exp_energy_kept = 0;  // share of the Gram eigenvalues the truncation keeps
  double train_rms = 0;                            // the model's face for each training (identity, expression) against it
  std::optional<double> held_out_rms;              // held_out_fit_rms, when measured
};
BilinearQuality bilinear_quality(const BilinearModel& bm, const FaceTensor& tensor);

// Marker RMS of fitting the bilinear model (non-rigid) to `count` new
// subjects of `model` (identity weights drawn from its identity_sigma), each
// with one or two of the tensor's expressions mixed at weights 0.3–1:
// how well the model generalizes beyond its training faces.
double held_out_fit_rms(const BilinearModel& bm, const FaceModel& model, const FaceTensor& tensor, int count, uint64_t seed);

}  // namespace furrow
