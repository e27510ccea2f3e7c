// `make bench`, geometry: for procedural target faces of about 500, 10k and
// 30k vertices, the cost of each section-6 step: deformation-transfer
// factorization, a frame's transfer with the factorization reused,
// registration (the target's neutral onto a 6k-vertex reference), adaptive
// subdivision, and a whole wrinkle-transfer frame (Eq. 15); then the
// registration alone with CHOLMOD's supernodal Cholesky (the default)
// against Eigen's simplicial LDLᵀ (what it used before), with residuals.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <vector>
#include <cmath>

#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "base/geometry/mesh_arrays.h"
#include "nodes/stages/registration/nonrigid_icp.h"
#include "nodes/stages/subdivision/adaptive_loop.h"
#include "nodes/stages/transfer/wrinkle_transfer.h"
#include "bench_targets.h"

using namespace furrow;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Each figure the median of 5 (the factorizations and setups once: they
// are the slow ones and vary less).
template <class F>
double median5(F f) {
  std::vector<double> v;
  for (int r = 0; r < 5; ++r) {
    const auto t = std::chrono::steady_clock::now();
    f();
    v.push_back(seconds_since(t));
  }
  std::sort(v.begin(), v.end());
  return v[2];
}

// The geometry stages on a target of `rows` rows: one line of the table.
void geometry_row(int rows, const FaceModel& ref, const Eigen::MatrixX3i& rF, const Eigen::MatrixX3d& ref_n, const Eigen::VectorXd& w_exp,
                  const Eigen::MatrixX3d& ref_e, const Eigen::MatrixX3d& ref_ew) {
  const bench::Target target = bench::make_target(rows, ref, w_exp);
  const Eigen::MatrixX3i& tF = target.F;
  const Eigen::MatrixX3d &tn = target.neutral, &te = target.expression;
  const std::vector<std::pair<int, int>>& markers = target.to_reference;
  auto t0 = std::chrono::steady_clock::now();
  const DeformationTransfer dt(tF, tn);
  const double factor = seconds_since(t0);
  // A frame of deformation transfer is the source's gradients and the solve.
  const double frame = median5([&] { (void)dt.solve(deformation_gradients(tF, tn, te), te.row(0)); });

  t0 = std::chrono::steady_clock::now();
  const Registration registered = register_nonrigid(tF, tn, rF, ref_n, markers, NonRigidIcpOptions{});
  const double register_s = seconds_since(t0);
  (void)registered;
  t0 = std::chrono::steady_clock::now();
  WrinkleTransfer wt(tF, tn, rF, ref_n, markers);  // registration, surface locators, factorization
  wt.keep_reference_low_frequencies(kReferenceLowFrequencyLength);  // and the low-pass's, as transfer.wrinkles does
  const double setup = seconds_since(t0);

  Eigen::MatrixXd d(tn.rows(), 1);
  for (Eigen::Index i = 0; i < d.rows(); ++i) d(i, 0) = tn(i, 1) > 4 ? 0.05 : 0.0;  // the forehead
  AdaptiveLoopOptions so;
  so.epsilon = 0.01, so.levels = 1, so.rule = "all";
  t0 = std::chrono::steady_clock::now();
  const SubdivisionPlan plan = plan_adaptive_loop(tF, {}, d, so);
  const double subdiv = seconds_since(t0);

  TriangleTransforms prev;
  (void)wt.frame(te, ref_e, ref_ew, prev, 0.2, &prev);
  const double transfer = median5([&] { (void)wt.frame(te, ref_e, ref_ew, prev, 0.2, &prev); });
  fmt::print("{:>8} {:>8} | {:>10.3f} {:>10.4f} {:>12.2f} {:>10.2f} {:>11.3f} {:>12.4f}   (subdivided to {} faces)\n", tn.rows(),
             tF.rows(), factor, frame, register_s, setup, subdiv, transfer, plan.F.rows());
}

// The registration with both sparse solvers, on every target size.
void solver_rows(const FaceModel& ref, const Eigen::MatrixX3i& rF, const Eigen::MatrixX3d& ref_n, const Eigen::VectorXd& w_exp) {
  for (int rows : bench::kTargetRows) {
    const bench::Target target = bench::make_target(rows, ref, w_exp);
    double supernodal_s = 0;
    for (bool supernodal : {true, false}) {
      NonRigidIcpOptions o;
      o.supernodal = supernodal;
      const auto t0 = std::chrono::steady_clock::now();
      const Registration r = register_nonrigid(target.F, target.neutral, rF, ref_n, target.to_reference, o);
      const double s = seconds_since(t0);
      if (supernodal) supernodal_s = s;
      fmt::print("{:>8} {:>11} | {:>9.2f} {:>11.5f} {:>11.5f} {:>11.5f} {:>9.4f} | {:>7}\n", target.neutral.rows(),
                 supernodal ? "supernodal" : "simplicial", s, r.report.surface_rms, r.report.accepted_rms, r.report.marker_rms,
                 r.report.rejected_fraction, supernodal ? std::string("1.0") : fmt::format("{:.1f}", s / supernodal_s));
    }
  }
}

}  // namespace

int main() {
  const FaceModel ref = make_procedural_face();
  const Eigen::MatrixX3i rF = triangles_of(ref.neutral);
  const Eigen::VectorXd w0 = Eigen::VectorXd::Zero(ref.n_identity_modes());
  const Eigen::MatrixX3d ref_n = identity_face(ref, w0);
  const Eigen::VectorXd w_exp = expression_weights(ref, {"browInnerUp_L=0.8", "browInnerUp_R=0.8", "mouthSmile_L=0.6", "mouthSmile_R=0.6"});
  const Eigen::MatrixX3d ref_e = expression_face(ref, w0, w_exp);
  Eigen::MatrixX3d ref_ew = ref_e;
  for (Eigen::Index i = 0; i < ref_ew.rows(); ++i) ref_ew(i, 2) += 0.02 * std::cos(2 * M_PI * ref_n(i, 1) / 0.8);
  fmt::print("geometry (reference: procedural face, {} vertices)\n", ref_n.rows());
  fmt::print("{:>8} {:>8} | {:>10} {:>10} {:>12} {:>10} {:>11} {:>12}\n", "vertices", "faces", "factor s", "frame s", "register s",
             "setup s", "subdiv s", "transfer s");
  for (int rows : bench::kTargetRows) geometry_row(rows, ref, rF, ref_n, w_exp, ref_e, ref_ew);
  fmt::print("factor: DT factorization of the target; frame: one expression's gradients and solve with it reused (median\n"
             "of 5); register: the target's neutral onto the reference alone (NICP, 8 stiffness stages x 3); setup: the\n"
             "whole transfer set-up (registration, surface locators, factorization); transfer: a whole Eq. 15 wrinkle-\n"
             "transfer frame (surface points placed, transforms, solve; median of 5). Synthesis before it (WEN + decoder)\n"
             "is in the learning bench.\n");

  fmt::print("\nregistration, the target's neutral onto the reference: supernodal (CHOLMOD) vs simplicial (Eigen)\n");
  fmt::print("{:>8} {:>11} | {:>9} {:>11} {:>11} {:>11} {:>9} | {:>7}\n", "vertices", "solver", "seconds", "surface", "accepted",
             "markers", "rejected", "ratio");
  solver_rows(ref, rF, ref_n, w_exp);
  fmt::print("surface: RMS distance of every registered vertex to the reference (cm); accepted: over vertices with an\n"
             "accepted match; markers: RMS (cm); rejected: share of vertices without a match; ratio: seconds over the\n"
             "supernodal run's. Same matrices, same answer: the solvers differ in speed only.\n");
}
