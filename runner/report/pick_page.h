#pragma once
// The landmark picking page (`furrow pick MESH`): DIR/pick.html and
// DIR/pick/ (the mesh as a script, the page's code, three.js), which work
// from the file system with nothing fetched. The user clicks the named
// iBUG points on the mesh and saves target_landmarks.csv (68 vertex
// indices of the file, -1 where none), what the transfer graphs'
// target_landmarks_file reads.
//
//   furrow::report::PickOptions o;
//   o.landmarks_file = "X/target_landmarks.csv";   // a run's, shown for correction (optional)
//   auto page = furrow::report::write_pick_page("scan.obj", "scan_pick", o);
#include <filesystem>
#include <functional>
#include <string>

namespace furrow::report {

struct PickOptions {
  std::filesystem::path landmarks_file;  // 68 file vertex indices to start from (empty: none)
  std::function<void(const std::string&)> warn;
};

// The page's path. Throws std::runtime_error naming the file for a mesh or
// landmark list that cannot be read, or a page that cannot be written.
std::filesystem::path write_pick_page(const std::filesystem::path& mesh_file, const std::filesystem::path& out_dir,
                                      const PickOptions& options);

}  // namespace furrow::report
