// furrow pick MESH: the landmark picking page for a mesh (runner/report/pick_page.h).
#include <cstdio>
#include <filesystem>

#include "runner/cli.h"
#include "runner/report/pick_page.h"

namespace fs = std::filesystem;

namespace furrow::cli {

int cmd_pick(const PickArgs& a) {
  if (!fs::exists(a.mesh)) {
    std::fprintf(stderr, "furrow pick: %s: no such file\n", a.mesh.c_str());
    return kUsage;
  }
  if (!a.landmarks.empty() && !fs::exists(a.landmarks)) {
    std::fprintf(stderr, "furrow pick: --landmarks %s: no such file\n", a.landmarks.c_str());
    return kUsage;
  }
  report::PickOptions o;
  o.landmarks_file = a.landmarks;
  o.warn = [](const std::string& m) { std::fprintf(stderr, "pick: %s\n", m.c_str()); };
  const fs::path out = a.out.empty() ? fs::path(fs::path(a.mesh).stem().string() + "_pick") : fs::path(a.out);
  const fs::path page = report::write_pick_page(a.mesh, out, o);
  std::printf("%s\n", fs::absolute(page).c_str());
  std::fprintf(stderr,
               "open it in a browser (file://%s), click the five points it asks for first (or more), save "
               "target_landmarks.csv, then give it to the run: --set target_landmarks_file=target_landmarks.csv\n",
               fs::absolute(page).c_str());
  return kOk;
}

}  // namespace furrow::cli
