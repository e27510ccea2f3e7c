#include "nodes/stages/face_model/face_model.h"

#include <stdexcept>

#include "base/geometry/mesh_arrays.h"

namespace furrow {

int FaceModel::expression_index(const std::string& expression) const {
  for (size_t i = 0; i < expression_names.size(); ++i)
    if (expression_names[i] == expression) return int(i);
  return -1;
}

void FaceModel::check() const {
  const Eigen::Index rows = Eigen::Index(3 * n_vertices());
  auto fail = [&](const std::string& what) { throw std::invalid_argument("face model '" + name + "': " + what); };
  if (n_vertices() == 0) fail("the neutral mesh has no vertices");
  if (identity_modes.size() && identity_modes.rows() != rows) fail("identity modes have the wrong number of rows");
  if (expression_deltas.size() && expression_deltas.rows() != rows) fail("expression deltas have the wrong number of rows");
  if (size_t(identity_modes.cols()) != identity_names.size()) fail("identity mode names do not match the modes");
  if (size_t(expression_deltas.cols()) != expression_names.size()) fail("expression names do not match the deltas");
  if (!identity_modes.allFinite() || !expression_deltas.allFinite()) fail("modes contain NaN or Inf");
  for (int l : landmarks)
    if (l < -1 || (l >= 0 && size_t(l) >= n_vertices())) fail("landmark index " + std::to_string(l) + " is out of range");
}

Eigen::VectorXd expression_weights(const FaceModel& model, const std::vector<std::string>& specs) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(model.n_expressions());
  for (const std::string& spec : specs) {
    const auto eq = spec.find('=');
    const std::string name = spec.substr(0, eq);
    double weight = 1;
    if (eq != std::string::npos) {
      try {
        size_t used = 0;
        weight = std::stod(spec.substr(eq + 1), &used);
        if (used != spec.size() - eq - 1) throw std::invalid_argument("trailing text");
      } catch (const std::exception&) {
        throw std::invalid_argument("expression weight '" + spec + "' is not name=number");
      }
    }
    const int i = model.expression_index(name);
    if (i < 0) {
      std::string known;
      for (auto& n : model.expression_names) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument("face model '" + model.name + "' has no expression '" + name + "' (it has: " + known + ")");
    }
    w[i] += weight;
  }
  return w;
}

Eigen::VectorXd expression_from_entry(const FaceModel& model, const std::string& entry) {
  if (entry == "neutral") return Eigen::VectorXd::Zero(model.n_expressions());
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t plus; (plus = entry.find('+', start)) != std::string::npos; start = plus + 1)
    parts.push_back(entry.substr(start, plus - start));
  parts.push_back(entry.substr(start));
  return expression_weights(model, parts);
}

void set_mesh_positions(TriMesh& mesh, const Eigen::MatrixX3d& positions) {
  if (positions.rows() != Eigen::Index(mesh.n_vertices()))
    throw std::invalid_argument("positions have " + std::to_string(positions.rows()) + " rows for " +
                                std::to_string(mesh.n_vertices()) + " vertices");
  for (auto v : mesh.vertices()) {
    const int i = v.idx();
    mesh.set_point(v, TriMesh::Point(positions(i, 0), positions(i, 1), positions(i, 2)));
  }
}

TriMesh mesh_with_positions(const TriMesh& topology, const Eigen::MatrixX3d& positions) {
  TriMesh m = topology;
  set_mesh_positions(m, positions);
  return m;
}

// The stacked neutral plus the modes' contribution: the sums a linear model
// is made of, done in its own layout.
static Eigen::VectorXd stacked_identity_face(const FaceModel& model, const Eigen::VectorXd& w_id) {
  Eigen::VectorXd p = stacked_of(positions_of(model.neutral));
  const Eigen::Index k = std::min<Eigen::Index>(w_id.size(), model.identity_modes.cols());
  if (k > 0) p += model.identity_modes.leftCols(k) * w_id.head(k);
  return p;
}

Eigen::MatrixX3d identity_face(const FaceModel& model, const Eigen::VectorXd& w_id) {
  return rows_of(stacked_identity_face(model, w_id));
}

Eigen::VectorXd vertex_areas(const TriMesh& topology, const Eigen::MatrixX3d& positions) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(Eigen::Index(topology.n_vertices()));
  for (auto f : topology.faces()) {
    int idx[3], k = 0;
    for (auto v : topology.fv_range(f)) idx[k++] = v.idx();
    const Eigen::Vector3d p0 = positions.row(idx[0]).transpose(), p1 = positions.row(idx[1]).transpose(),
                          p2 = positions.row(idx[2]).transpose();
    const double area = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    for (int i : idx) a[i] += area / 3.0;
  }
  return a;
}

Eigen::MatrixX3d expression_face(const FaceModel& model, const Eigen::VectorXd& w_id, const Eigen::VectorXd& w_exp,
                                 bool retarget) {
  const Eigen::VectorXd p = stacked_identity_face(model, w_id);
  const Eigen::Index k = std::min<Eigen::Index>(w_exp.size(), model.expression_deltas.cols());
  if (k == 0) return rows_of(p);
  Eigen::VectorXd delta = model.expression_deltas.leftCols(k) * w_exp.head(k);
  if (retarget) {
    const Eigen::VectorXd a0 = vertex_areas(model.neutral, positions_of(model.neutral));
    const Eigen::VectorXd a1 = vertex_areas(model.neutral, rows_of(p));
    for (Eigen::Index v = 0; v < a0.size(); ++v) {
      const double s = a0[v] > 0 ? std::sqrt(std::max(a1[v], 0.0) / a0[v]) : 1.0;
      delta.segment<3>(3 * v) *= s;
    }
  }
  return rows_of(p + delta);
}

}  // namespace furrow
