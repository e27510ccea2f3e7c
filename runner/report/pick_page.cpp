#include "runner/report/pick_page.h"

#include <fmt/format.h>

#include <map>
#include <nlohmann/json.hpp>

#include "base/io/atomic_file.h"
#include "base/geometry/mesh_arrays.h"
#include "nodes/stages/face_model/landmark_file.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "runner/report/report.h"
#include "runner/report/three_vendor.h"

namespace fs = std::filesystem;

namespace furrow::report {

fs::path write_pick_page(const fs::path& mesh_file, const fs::path& out_dir, const PickOptions& o) {
  // Loaded as mesh.load loads it (windings made consistent, stray vertices
  // dropped), so what is picked is what the run registers; the indices
  // written are the file's.
  MeshReadOptions ro;
  ro.orient = true;
  ro.drop_unreferenced = true;
  MeshReadReport rep;
  const TriMesh mesh = read_mesh(mesh_file, ro, &rep);
  const Eigen::MatrixX3d V = positions_of(mesh);
  const Eigen::MatrixX3i F = triangles_of(mesh);
  nlohmann::json d;
  d["name"] = mesh_file.filename().string();
  std::vector<double> positions(size_t(V.size()));
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    for (int c = 0; c < 3; ++c) positions[size_t(3 * v + c)] = V(v, c);
  std::vector<int> triangles(size_t(F.size()));
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 0; c < 3; ++c) triangles[size_t(3 * t + c)] = F(t, c);
  std::vector<long> file_index(size_t(V.rows()));
  std::map<long, int> of_file;
  for (size_t v = 0; v < file_index.size(); ++v) {
    file_index[v] = rep.source_vertex.empty() ? long(v) : long(rep.source_vertex[v]);
    of_file[file_index[v]] = int(v);
  }
  d["positions"] = positions;
  d["triangles"] = triangles;
  d["file_index"] = file_index;
  std::vector<int> given(68, -1);
  if (!o.landmarks_file.empty()) {
    const std::vector<double> marks = read_landmark_file(o.landmarks_file);
    if (marks.size() != 68)
      throw std::runtime_error(fmt::format("{} has {} entries; the iBUG order has 68", o.landmarks_file.string(), marks.size()));
    for (size_t k = 0; k < marks.size(); ++k) {
      if (marks[k] < 0) continue;
      auto it = of_file.find(long(marks[k]));
      if (it == of_file.end()) {
        if (o.warn) o.warn(fmt::format("{}: landmark {} is file vertex {}, which the mesh does not use: left out",
                                       o.landmarks_file.string(), k, marks[k]));
        continue;
      }
      given[k] = it->second;
    }
  }
  d["landmarks"] = given;
  fs::create_directories(out_dir / "pick");
  copy_three_js(out_dir / "pick" / "vendor", o.warn);
  write_file_atomic(out_dir / "pick" / "mesh.js", "furrowPick(" + d.dump() + ");\n");
  write_file_atomic(out_dir / "pick" / "pick.js", report_asset("pick.js"));
  write_file_atomic(out_dir / "pick" / "view_turns.js", report_asset("view_turns.js"));
  const fs::path page = out_dir / "pick.html";
  write_file_atomic(page, report_asset("pick.html"));
  return page;
}

}  // namespace furrow::report
