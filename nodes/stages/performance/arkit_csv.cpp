#include "nodes/stages/performance/arkit_csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace furrow {
namespace {

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && std::isspace(static_cast<unsigned char>(cell.back()))) cell.pop_back();
    size_t start = 0;
    while (start < cell.size() && std::isspace(static_cast<unsigned char>(cell[start]))) ++start;
    cells.push_back(cell.substr(start));
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// The rotation columns Live Link Face writes after the 52 weights.
bool is_rotation(const std::string& name) {
  static const std::vector<std::string> rotations = {"HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw", "LeftEyePitch",
                                                     "LeftEyeRoll", "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};
  return std::find(rotations.begin(), rotations.end(), name) != rotations.end();
}

bool parse_number(const std::string& cell, double& out) {
  if (cell.empty()) return false;
  char* end = nullptr;
  out = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && std::isfinite(out);
}

// hh:mm:ss:frame.fraction -> seconds; false where it is not one.
bool parse_timecode(const std::string& cell, double timecode_fps, double& seconds) {
  int h = 0, m = 0, s = 0;
  double frame = 0;
  char c1 = 0, c2 = 0, c3 = 0;
  std::istringstream in(cell);
  if (!(in >> h >> c1 >> m >> c2 >> s >> c3 >> frame) || c1 != ':' || c2 != ':' || c3 != ':' || !in.eof()) return false;
  if (h < 0 || m < 0 || m >= 60 || s < 0 || s >= 60 || frame < 0) return false;
  seconds = 3600.0 * h + 60.0 * m + s + frame / timecode_fps;
  return true;
}

}  // namespace

const std::vector<std::string>& arkit_blendshape_names() {
  static const std::vector<std::string> names = {
      "EyeBlinkLeft",     "EyeLookDownLeft",   "EyeLookInLeft",     "EyeLookOutLeft",    "EyeLookUpLeft",   "EyeSquintLeft",
      "EyeWideLeft",      "EyeBlinkRight",     "EyeLookDownRight",  "EyeLookInRight",    "EyeLookOutRight", "EyeLookUpRight",
      "EyeSquintRight",   "EyeWideRight",      "JawForward",        "JawRight",          "JawLeft",         "JawOpen",
      "MouthClose",       "MouthFunnel",       "MouthPucker",       "MouthRight",        "MouthLeft",       "MouthSmileLeft",
      "MouthSmileRight",  "MouthFrownLeft",    "MouthFrownRight",   "MouthDimpleLeft",   "MouthDimpleRight", "MouthStretchLeft",
      "MouthStretchRight", "MouthRollLower",   "MouthRollUpper",    "MouthShrugLower",   "MouthShrugUpper", "MouthPressLeft",
      "MouthPressRight",  "MouthLowerDownLeft", "MouthLowerDownRight", "MouthUpperUpLeft", "MouthUpperUpRight", "BrowDownLeft",
      "BrowDownRight",    "BrowInnerUp",       "BrowOuterUpLeft",   "BrowOuterUpRight",  "CheekPuff",       "CheekSquintLeft",
      "CheekSquintRight", "NoseSneerLeft",     "NoseSneerRight",    "TongueOut"};
  return names;
}

std::string furrow_expression_name(const std::string& arkit) {
  std::string n = arkit;
  if (n.empty()) return n;
  n[0] = char(std::tolower(static_cast<unsigned char>(n[0])));
  auto ends = [&](const std::string& s) { return n.size() > s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0; };
  // JawLeft, MouthRight: the direction is the shape, not its side (ICT's jawLeft, mouthRight).
  if (n == "jawLeft" || n == "jawRight" || n == "mouthLeft" || n == "mouthRight") return n;
  if (ends("Left")) n = n.substr(0, n.size() - 4) + "_L";
  else if (ends("Right")) n = n.substr(0, n.size() - 5) + "_R";
  return n;
}

std::string rig_expression_name(const std::string& rig_name) {
  const size_t cut = rig_name.find_last_of(".:|");
  return furrow_expression_name(cut == std::string::npos ? rig_name : rig_name.substr(cut + 1));
}

WeightTrack read_arkit_csv(const std::filesystem::path& file, const ArkitCsvOptions& options, std::vector<std::string>& warnings) {
  if (!(options.timecode_fps > 0)) throw std::invalid_argument("read_arkit_csv: the timecode rate must be positive");
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot be read", file.string()));
  std::string line;
  int line_no = 0;
  // The header: the first line that is not blank.
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") != std::string::npos) break;
    line.clear();
  }
  if (line.empty()) throw std::runtime_error(fmt::format("{}: empty: no header line (Timecode,BlendShapeCount,EyeBlinkLeft,...)", file.string()));
  if (line.size() >= 3 && static_cast<unsigned char>(line[0]) == 0xEF) line = line.substr(3);  // a UTF-8 byte-order mark
  const std::vector<std::string> header = split_cells(line);
  if (header.size() < 3 || header[0] != "Timecode" || header[1] != "BlendShapeCount")
    throw std::runtime_error(fmt::format("{}:{}: the header starts '{}', not 'Timecode,BlendShapeCount,' (the Live Link Face "
                                         "layout: the timecode, the count, then the blendshape names)",
                                         file.string(), line_no, line.substr(0, 60)));
  const std::vector<std::string>& known = arkit_blendshape_names();
  WeightTrack t;
  std::map<std::string, size_t> column_of;  // ARKit name -> weights column
  for (const std::string& n : known) column_of[n] = t.names.size(), t.names.push_back(furrow_expression_name(n));
  std::vector<long> column(header.size(), -1);  // header column -> weights column (-1: not a weight)
  std::vector<std::string> unknown, rotations;
  std::map<std::string, int> seen;
  for (size_t c = 2; c < header.size(); ++c) {
    if (seen[header[c]]++) throw std::runtime_error(fmt::format("{}:{}: column '{}' appears twice", file.string(), line_no, header[c]));
    if (auto it = column_of.find(header[c]); it != column_of.end()) column[c] = long(it->second);
    else if (is_rotation(header[c])) rotations.push_back(header[c]);
    else unknown.push_back(header[c]);
  }
  std::vector<std::string> missing;
  for (const std::string& n : known)
    if (!seen.count(n)) missing.push_back(n);
  if (!unknown.empty())
    warnings.push_back(fmt::format("{}: {} column(s) that are no ARKit blendshape, ignored: {}", file.string(), unknown.size(), fmt::join(unknown, ", ")));
  if (!missing.empty())
    warnings.push_back(fmt::format("{}: {} ARKit blendshape(s) missing, taken as 0: {}", file.string(), missing.size(), fmt::join(missing, ", ")));
  if (!rotations.empty())
    warnings.push_back(fmt::format("{}: the head and eye rotations ({}) are not used", file.string(), fmt::join(rotations, ", ")));
  std::vector<std::vector<double>> rows;
  double first = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::vector<std::string> cells = split_cells(line);
    if (cells.size() != header.size())
      throw std::runtime_error(fmt::format("{}:{}: {} cells, the header has {}", file.string(), line_no, cells.size(), header.size()));
    double seconds = 0;
    if (!parse_timecode(cells[0], options.timecode_fps, seconds))
      throw std::runtime_error(fmt::format("{}:{}: timecode '{}' is not hh:mm:ss:frame.fraction", file.string(), line_no, cells[0]));
    if (t.times.empty()) first = seconds;
    const double time = seconds - first;
    if (!t.times.empty() && time < t.times.back())
      throw std::runtime_error(fmt::format("{}:{}: timecode {} is before the row above's ({:.4f} s earlier): the rows must be in time order",
                                           file.string(), line_no, cells[0], t.times.back() - time));
    std::vector<double> w(t.names.size(), 0.0);
    for (size_t c = 1; c < cells.size(); ++c) {
      double v = 0;
      if (!parse_number(cells[c], v))
        throw std::runtime_error(fmt::format("{}:{}: column {} ('{}'): '{}' is not a number", file.string(), line_no, c + 1, header[c], cells[c]));
      if (column[c] >= 0) w[size_t(column[c])] = v;
    }
    t.times.push_back(time);
    rows.push_back(std::move(w));
  }
  if (rows.empty()) throw std::runtime_error(fmt::format("{}:{}: a header and no rows: nothing was captured", file.string(), line_no));
  t.weights.resize(Eigen::Index(rows.size()), Eigen::Index(t.names.size()));
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t k = 0; k < t.names.size(); ++k) t.weights(Eigen::Index(r), Eigen::Index(k)) = rows[r][k];
  return t;
}

WeightTrack resample(const WeightTrack& track, double fps) {
  if (!(fps > 0)) throw std::invalid_argument("resample: fps must be positive");
  WeightTrack out;
  out.names = track.names;
  const size_t n = track.times.size();
  if (n == 0) return out;
  const double end = track.times.back();
  const size_t frames = size_t(std::floor(end * fps + 1e-9)) + 1;
  out.weights.resize(Eigen::Index(frames), track.weights.cols());
  size_t i = 0;  // track.times[i] <= t < track.times[i + 1]
  for (size_t f = 0; f < frames; ++f) {
    const double t = double(f) / fps;
    out.times.push_back(t);
    while (i + 1 < n && track.times[i + 1] <= t) ++i;
    if (i + 1 >= n || track.times[i + 1] == track.times[i]) {
      out.weights.row(Eigen::Index(f)) = track.weights.row(Eigen::Index(i));
      continue;
    }
    const double a = (t - track.times[i]) / (track.times[i + 1] - track.times[i]);
    out.weights.row(Eigen::Index(f)) = (1 - a) * track.weights.row(Eigen::Index(i)) + a * track.weights.row(Eigen::Index(i + 1));
  }
  return out;
}

}  // namespace furrow
