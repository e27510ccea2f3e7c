#include "nodes/stages/face_model/facewarehouse.h"

#include <fmt/format.h>

#include <cstdint>
#include <fstream>

#include "base/geometry/mesh_arrays.h"
#include "nodes/stages/mesh_io/obj_reader.h"

namespace furrow {
namespace fs = std::filesystem;

BlendshapeFile read_facewarehouse_bs(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  int32_t header[3];
  if (!in.read(reinterpret_cast<char*>(header), sizeof(header)))
    throw std::runtime_error(file.string() + ": too short for the 12-byte header");
  const int32_t shapes = header[0], vertices = header[1], faces = header[2];
  if (shapes < 0 || shapes > 10000 || vertices <= 0 || vertices > 10000000 || faces < 0)
    throw std::runtime_error(fmt::format("{}: implausible header (shapes {}, vertices {}, faces {})", file.string(), shapes,
                                         vertices, faces));
  BlendshapeFile bs;
  bs.vertices = vertices, bs.faces = faces;
  std::vector<float> buf(size_t(vertices) * 3);
  for (int s = 0; s <= shapes; ++s) {
    if (!in.read(reinterpret_cast<char*>(buf.data()), std::streamsize(buf.size() * sizeof(float))))
      throw std::runtime_error(fmt::format("{}: ends inside shape {} of {} (file truncated?)", file.string(), s, shapes + 1));
    Eigen::MatrixX3d p(vertices, 3);
    for (size_t i = 0; i < buf.size(); ++i) {
      if (!std::isfinite(buf[i]))
        throw std::runtime_error(fmt::format("{}: shape {} vertex {} is not finite", file.string(), s, i / 3));
      p(Eigen::Index(i / 3), Eigen::Index(i % 3)) = buf[i];
    }
    bs.shapes.push_back(std::move(p));
  }
  return bs;
}

void write_facewarehouse_bs(const fs::path& file, const BlendshapeFile& bs) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
  const int32_t header[3] = {int32_t(bs.shapes.size()) - 1, bs.vertices, bs.faces};
  out.write(reinterpret_cast<const char*>(header), sizeof(header));
  for (const auto& s : bs.shapes)
    for (Eigen::Index v = 0; v < s.rows(); ++v)
      for (int c = 0; c < 3; ++c) {
        const float f = float(s(v, c));
        out.write(reinterpret_cast<const char*>(&f), sizeof(f));
      }
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

FaceModel load_facewarehouse(const FaceWarehouseOptions& opt) {
  if (opt.testers.empty()) throw std::runtime_error("FaceWarehouse: no tester folders given");
  FaceModel model;
  model.name = "facewarehouse";
  model.units = opt.units;
  model.neutral = read_obj(opt.topology_obj);
  const int nv = int(model.neutral.n_vertices());
  std::vector<BlendshapeFile> testers;
  for (const auto& t : opt.testers) {
    const fs::path f = t / "Blendshape" / "shape.bs";
    testers.push_back(read_facewarehouse_bs(fs::exists(f) ? f : t));
    const auto& b = testers.back();
    if (b.vertices != nv)
      throw std::runtime_error(fmt::format("{}: {} vertices, but the topology OBJ {} has {}", f.string(), b.vertices,
                                           opt.topology_obj.string(), nv));
    if (b.shapes.size() != testers.front().shapes.size())
      throw std::runtime_error(fmt::format("{}: {} shapes, the first tester has {}", f.string(), b.shapes.size(),
                                           testers.front().shapes.size()));
  }
  const Eigen::MatrixX3d& base = testers.front().shapes.front();
  set_mesh_positions(model.neutral, base);
  // The model's modes are stacked columns (face_model.h).
  model.identity_modes.resize(3 * nv, Eigen::Index(testers.size() - 1));
  for (size_t k = 1; k < testers.size(); ++k) {
    model.identity_modes.col(Eigen::Index(k - 1)) = stacked_of(testers[k].shapes.front() - base);
    model.identity_names.push_back(opt.testers[k].filename().string());
  }
  const size_t shapes = testers.front().shapes.size() - 1;
  model.expression_deltas = Eigen::MatrixXd::Zero(3 * nv, Eigen::Index(shapes));
  for (size_t s = 0; s < shapes; ++s) {
    for (const auto& b : testers) model.expression_deltas.col(Eigen::Index(s)) += stacked_of(b.shapes[s + 1] - b.shapes.front());
    model.expression_deltas.col(Eigen::Index(s)) /= double(testers.size());
    model.expression_names.push_back(fmt::format("pose_{}", s + 1));
  }
  model.landmarks = opt.landmarks;
  model.check();
  return model;
}

}  // namespace furrow
