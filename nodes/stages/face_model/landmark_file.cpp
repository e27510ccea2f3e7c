#include "nodes/stages/face_model/landmark_file.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "base/io/npy.h"

namespace furrow {

std::vector<double> read_landmark_file(const std::filesystem::path& path) {
  if (path.extension() == ".npy") return read_npy(path).data;
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot read the landmark list", path.string()));
  std::vector<double> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    for (char& c : line)
      if (c == ',' || c == '[' || c == ']' || c == '\t' || c == '\r') c = ' ';
    std::istringstream words(line);
    for (std::string w; words >> w;) {
      size_t used = 0;
      double v = 0;
      try {
        v = std::stod(w, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != w.size())
        throw std::invalid_argument(fmt::format("{}:{}: '{}' is not a vertex index", path.string(), number, w));
      out.push_back(v);
    }
  }
  return out;
}

}  // namespace furrow
