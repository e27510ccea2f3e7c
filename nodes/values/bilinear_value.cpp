#include "nodes/values/bilinear_value.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"

namespace furrow {

void BilinearModelValue::serialize(BinaryWriter& w) const {
  w.i64(model.vertices);
  write_eigen(w, model.core);
  write_eigen(w, model.u_id);
  write_eigen(w, model.u_exp);
  write_eigen(w, model.id_energy);
  write_eigen(w, model.exp_energy);
  w.u64(model.expression_names.size());
  for (auto& s : model.expression_names) w.str(s);
  w.i64(model.neutral_expression);
  w.pod_vector(landmarks);
  w.str(units);
}

void BilinearModelValue::hash(Hasher& h) const {
  BinaryWriter w;
  serialize(w);
  h.add(w.data());
}

size_t BilinearModelValue::byte_size() const {
  return sizeof(*this) + size_t(model.core.size() + model.u_id.size() + model.u_exp.size()) * sizeof(double);
}

std::vector<std::filesystem::path> BilinearModelValue::export_to(const std::filesystem::path& p) const {
  auto file = with_default_extension(p, ".json");
  auto mat = [](const Eigen::MatrixXd& m) {
    std::vector<std::vector<double>> rows(size_t(m.rows()));
    for (Eigen::Index r = 0; r < m.rows(); ++r) rows[size_t(r)].assign(m.cols(), 0), Eigen::Map<Eigen::RowVectorXd>(rows[size_t(r)].data(), m.cols()) = m.row(r);
    return rows;
  };
  nlohmann::ordered_json j;
  j["vertices"] = model.vertices;
  j["k_id"] = model.k_id();
  j["k_exp"] = model.k_exp();
  j["units"] = units;
  j["expressions"] = model.expression_names;
  j["neutral_expression"] = model.neutral_expression;
  j["id_energy"] = std::vector<double>(model.id_energy.data(), model.id_energy.data() + model.id_energy.size());
  j["exp_energy"] = std::vector<double>(model.exp_energy.data(), model.exp_energy.data() + model.exp_energy.size());
  j["u_id"] = mat(model.u_id);
  j["u_exp"] = mat(model.u_exp);
  write_file_atomic(file, j.dump(1) + "\n");
  return {file};
}

std::string BilinearModelValue::summary() const {
  return fmt::format("bilinear model: {} vertices, {} identity x {} expression components ({} x {} training faces)",
                     model.vertices, model.k_id(), model.k_exp(), model.u_id.rows(), model.u_exp.rows());
}

static ValueTypeInfo bilinear_info() {
  return {BilinearModelValue::kType, 1, "a bilinear face model (reduced core and factor matrices, Eq. 1-3)",
          [](BinaryReader& r, uint32_t) -> ValuePtr {
            auto v = std::make_shared<BilinearModelValue>();
            BilinearModel& m = v->model;
            m.vertices = int(r.i64());
            m.core = read_eigen(r);
            m.u_id = read_eigen(r);
            m.u_exp = read_eigen(r);
            m.id_energy = read_eigen(r);
            m.exp_energy = read_eigen(r);
            for (uint64_t i = 0, n = r.u64(); i < n; ++i) m.expression_names.push_back(r.str());
            m.neutral_expression = int(r.i64());
            v->landmarks = r.pod_vector<int>();
            v->units = r.str();
            if (m.core.rows() != 3 * Eigen::Index(m.vertices) || m.core.cols() != m.u_id.cols() * m.u_exp.cols())
              throw CorruptData("bilinear model: core shape does not match its factors");
            return v;
          }};
}
FURROW_VALUE_TYPE(bilinear_info);

}  // namespace furrow
