#include "nodes/stages/tensorize/uv_fit.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <stdexcept>
#include <string>

namespace furrow {

struct UvFit::Solver {
  std::vector<int> unknown_texel;  // texel index of each unknown
  std::vector<int> unknown_of;     // H·W: its unknown, −1 where the texel is fixed
  Eigen::SparseMatrix<double, Eigen::RowMajor> sampling;  // A: vertices × unknowns
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> normal;  // AᵀA + μI, factored
};

UvFit::UvFit(const TriMesh& mesh, int size, double prior_weight)
    : raster_(rasterize_uv(mesh, size, size)), prior_weight_(prior_weight), solver_(std::make_unique<Solver>()) {
  if (!(prior_weight > 0)) throw std::invalid_argument("tensorize: the fit's prior weight must be positive");
  const int H = size, W = size;
  Solver& s = *solver_;
  s.unknown_of.assign(size_t(H) * size_t(W), -1);
  auto unknown = [&](int texel) {
    int& u = s.unknown_of[size_t(texel)];
    if (u < 0) u = int(s.unknown_texel.size()), s.unknown_texel.push_back(texel);
    return u;
  };
  // Unknowns: every covered texel, and every texel a vertex's sample reads
  // (one ring outside an island's edge can be read).
  for (size_t t = 0; t < raster_.mask.size(); ++t)
    if (raster_.mask[t]) unknown(int(t));
  // A: sample_map's operator on the unknowns.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> S = sampling_operator(mesh, H, W);
  std::vector<Eigen::Triplet<double>> a;
  for (Eigen::Index v = 0; v < S.outerSize(); ++v)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(S, v); it; ++it) a.emplace_back(int(v), unknown(int(it.col())), it.value());
  const int n = int(s.unknown_texel.size());
  s.sampling.resize(Eigen::Index(mesh.n_vertices()), n);
  s.sampling.setFromTriplets(a.begin(), a.end());
  Eigen::SparseMatrix<double> normal = Eigen::SparseMatrix<double>(s.sampling.transpose()) * s.sampling;
  Eigen::SparseMatrix<double> prior(n, n);
  prior.setIdentity();
  normal += prior_weight_ * prior;
  s.normal.compute(normal);
  if (s.normal.info() != Eigen::Success)
    throw std::runtime_error("tensorize: the fitted encoding's normal matrix did not factor at " + std::to_string(size) + "²");
}

UvFit::~UvFit() = default;

std::vector<float> UvFit::encode(const Eigen::VectorXd& values) const {
  const Solver& s = *solver_;
  if (values.size() != s.sampling.rows())
    throw std::invalid_argument("tensorize: " + std::to_string(values.size()) + " values for " +
                                std::to_string(s.sampling.rows()) + " vertices");
  const std::vector<float> rasterized = values_to_map(raster_, values);
  Eigen::VectorXd prior(Eigen::Index(s.unknown_texel.size()));
  for (size_t u = 0; u < s.unknown_texel.size(); ++u) prior[Eigen::Index(u)] = rasterized[size_t(s.unknown_texel[u])];
  const Eigen::VectorXd x = s.normal.solve(s.sampling.transpose() * values + prior_weight_ * prior);
  std::vector<float> map(rasterized.size(), 0.f);
  std::vector<uint8_t> filled(rasterized.size(), 0);
  for (size_t u = 0; u < s.unknown_texel.size(); ++u) {
    map[size_t(s.unknown_texel[u])] = float(x[Eigen::Index(u)]);
    filled[size_t(s.unknown_texel[u])] = 1;
  }
  pad_map(map, std::move(filled), raster_.height, raster_.width, raster_.padding);
  return map;
}

}  // namespace furrow
