#include "nodes/stages/capture/capture.h"
#include "nodes/stages/capture/decoder_log.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>
#include <map>
#include <set>
#include <sstream>

#include "base/geometry/mesh_arrays.h"
#include "base/io/npy.h"
#include "base/geometry/vertex_normals.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "nodes/stages/wrinkles/strain_wrinkles.h"

namespace furrow {
namespace fs = std::filesystem;

namespace {

std::string frame_file(const std::string& pattern, int frame) {
  char buf[512];
  std::snprintf(buf, sizeof(buf), pattern.c_str(), frame);
  return buf;
}

std::string where(const fs::path& file, const YAML::Node& n) {
  return n.Mark().line >= 0 ? fmt::format("{}:{}", file.string(), n.Mark().line + 1) : file.string();
}

}  // namespace

CaptureInfo read_capture_info(const fs::path& folder) {
  const fs::path file = folder / "capture.yaml";
  YAML::Node y;
  try {
    y = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw CaptureError(file.string() + ": cannot open (not a capture folder?)");
  } catch (const YAML::Exception& e) {
    throw CaptureError(fmt::format("{}:{}: {}", file.string(), e.mark.line + 1, e.msg));
  }
  CaptureInfo c;
  c.folder = folder;
  auto get = [&](const char* key, auto& out, bool required) {
    const YAML::Node n = y[key];
    if (!n) {
      if (required) throw CaptureError(fmt::format("{}: missing '{}'", file.string(), key));
      return;
    }
    try {
      out = n.as<std::decay_t<decltype(out)>>();
    } catch (const YAML::Exception&) {
      throw CaptureError(fmt::format("{}: '{}' has the wrong type", where(file, n), key));
    }
  };
  std::string format;
  get("format", format, true);
  if (format != "furrow-capture 1")
    throw CaptureError(fmt::format("{}: format '{}' is not 'furrow-capture 1'", where(file, y["format"]), format));
  get("subject", c.subject, true);
  get("fps", c.fps, true);
  get("frames", c.frames, true);
  get("units", c.units, false);
  get("face_model", c.face_model, false);
  get("video", c.video, false);
  get("topology", c.topology, false);
  get("coarse", c.coarse, false);
  get("detailed", c.detailed, false);
  get("displacement", c.displacement, false);
  get("weights", c.weights, false);
  get("expression_names", c.expression_names, false);
  get("age", c.age, false);
  if (y["age"] && !(c.age >= 0 && c.age <= 150))
    throw CaptureError(fmt::format("{}: age {} is not a person's age in years", where(file, y["age"]), c.age));
  if (!(c.fps > 0)) throw CaptureError(fmt::format("{}: fps must be positive", where(file, y["fps"])));
  if (c.frames < 0) throw CaptureError(fmt::format("{}: frames must not be negative", where(file, y["frames"])));
  if (!c.detailed.empty() && !c.displacement.empty())
    throw CaptureError(file.string() + ": give either 'detailed' or 'displacement', not both");
  if ((!c.detailed.empty() || !c.displacement.empty()) && c.coarse.empty())
    throw CaptureError(file.string() + ": per-frame wrinkles need per-frame 'coarse' meshes");
  return c;
}

void write_capture_info(const CaptureInfo& c, const fs::path& file) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "format" << YAML::Value << "furrow-capture 1";
  e << YAML::Key << "subject" << YAML::Value << c.subject;
  e << YAML::Key << "fps" << YAML::Value << c.fps;
  e << YAML::Key << "frames" << YAML::Value << c.frames;
  e << YAML::Key << "units" << YAML::Value << c.units;
  e << YAML::Key << "face_model" << YAML::Value << c.face_model;
  e << YAML::Key << "video" << YAML::Value << c.video;
  e << YAML::Key << "topology" << YAML::Value << c.topology;
  if (!c.coarse.empty()) e << YAML::Key << "coarse" << YAML::Value << c.coarse;
  if (!c.detailed.empty()) e << YAML::Key << "detailed" << YAML::Value << c.detailed;
  if (!c.displacement.empty()) e << YAML::Key << "displacement" << YAML::Value << c.displacement;
  if (!c.weights.empty()) e << YAML::Key << "weights" << YAML::Value << c.weights;
  if (!c.expression_names.empty()) e << YAML::Key << "expression_names" << YAML::Value << YAML::Flow << c.expression_names;
  if (std::isfinite(c.age)) e << YAML::Key << "age" << YAML::Value << c.age;
  e << YAML::EndMap;
  std::ofstream out(file);
  out << e.c_str() << "\n";
  if (!out) throw CaptureError(file.string() + ": write failed");
}

std::vector<fs::path> capture_folders(const fs::path& path) {
  if (fs::exists(path / "capture.yaml")) return {path};
  const fs::path index = path / "captures.yaml";
  if (!fs::exists(index)) throw CaptureError(path.string() + ": neither capture.yaml nor captures.yaml found");
  YAML::Node y;
  try {
    y = YAML::LoadFile(index.string());
  } catch (const YAML::Exception& e) {
    throw CaptureError(fmt::format("{}:{}: {}", index.string(), e.mark.line + 1, e.msg));
  }
  std::vector<fs::path> out;
  if (!y["subjects"] || !y["subjects"].IsSequence()) throw CaptureError(index.string() + ": needs a 'subjects' list");
  for (auto s : y["subjects"]) out.push_back(path / s.as<std::string>());
  return out;
}

std::vector<float> read_npy_f32(const fs::path& file, std::vector<size_t>* shape_out) {
  if (!fs::exists(file)) throw CaptureError(file.string() + ": missing or unreadable");
  NpyArray a;
  try {
    a = read_npy(file);
  } catch (const std::runtime_error& e) {
    throw CaptureError(e.what());
  }
  if (shape_out) *shape_out = a.shape;
  return std::vector<float>(a.data.begin(), a.data.end());  // float32 files: exact
}

std::vector<int> resample_frames(int count, double src_fps, double dst_fps) {
  std::vector<int> keep;
  if (count <= 0) return keep;
  if (!(src_fps > 0) || !(dst_fps > 0)) throw std::invalid_argument("resample: frame rates must be positive");
  if (dst_fps >= src_fps) {
    for (int i = 0; i < count; ++i) keep.push_back(i);
    return keep;
  }
  const double duration = count / src_fps;
  for (int k = 0;; ++k) {
    const double t = k / dst_fps;
    if (t >= duration - 0.5 / src_fps) break;
    const int i = std::min(count - 1, int(std::lround(t * src_fps)));
    if (keep.empty() || keep.back() != i) keep.push_back(i);
  }
  return keep;
}

Eigen::VectorXd normal_displacement(const TriMesh& topology, const Eigen::MatrixX3d& coarse, const Eigen::MatrixX3d& detailed) {
  if (coarse.rows() != detailed.rows()) throw std::invalid_argument("normal_displacement: sizes differ");
  const Eigen::MatrixX3d n = vertex_normals(triangles_of(topology), coarse);
  Eigen::VectorXd d(n.rows());
  for (Eigen::Index v = 0; v < n.rows(); ++v) d[v] = (detailed.row(v) - coarse.row(v)).dot(n.row(v));
  return d;
}

namespace {

Eigen::MatrixX3d read_positions(const CaptureInfo& c, const std::string& pattern, int frame, size_t vertices) {
  const fs::path file = c.folder / frame_file(pattern, frame);
  if (!fs::exists(file))
    throw CaptureError(fmt::format("{}: frame {}: {} is missing", (c.folder / "capture.yaml").string(), frame, file.string()));
  Eigen::MatrixX3d p;
  if (file.extension() == ".npy") {
    std::vector<size_t> shape;
    const auto data = read_npy_f32(file, &shape);
    if (shape.size() != 2 || shape[1] != 3)
      throw CaptureError(fmt::format("{}: frame {}: {} is not a V × 3 array", (c.folder / "capture.yaml").string(), frame,
                                     file.string()));
    using RowsF = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;  // .npy C order: x y z per row
    p = Eigen::Map<const RowsF>(data.data(), Eigen::Index(shape[0]), 3).cast<double>();
  } else {
    p = positions_of(read_mesh(file));
  }
  if (size_t(p.rows()) != vertices)
    throw CaptureError(fmt::format("{}: frame {}: {} has {} vertices, the topology has {}",
                                   (c.folder / "capture.yaml").string(), frame, file.string(), p.rows(), vertices));
  if (!p.allFinite()) throw CaptureError(fmt::format("{}: frame {}: NaN or Inf coordinates", file.string(), frame));
  return p;
}

// weights.csv: frame, then identity and expression columns (header names id_*, exp_*).
struct WeightsTable {
  std::filesystem::path file;
  std::vector<int> id_cols, exp_cols;
  std::map<int, std::vector<double>> rows;  // by source frame
  void apply(CaptureFrame& f) const {
    auto it = rows.find(f.source_frame);
    if (it == rows.end()) throw CaptureError(fmt::format("{}: no row for frame {}", file.string(), f.source_frame));
    f.identity.resize(Eigen::Index(id_cols.size()));
    f.expression.resize(Eigen::Index(exp_cols.size()));
    for (size_t i = 0; i < id_cols.size(); ++i) f.identity[Eigen::Index(i)] = it->second[size_t(id_cols[i])];
    for (size_t i = 0; i < exp_cols.size(); ++i) f.expression[Eigen::Index(i)] = it->second[size_t(exp_cols[i])];
  }
};

WeightsTable read_weights(const CaptureInfo& c) {
  const fs::path file = c.folder / c.weights;
  std::ifstream in(file);
  if (!in) throw CaptureError(file.string() + ": missing");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) cols.push_back(h);
  WeightsTable t;
  t.file = file;
  for (size_t i = 1; i < cols.size(); ++i) (cols[i].rfind("id_", 0) == 0 ? t.id_cols : t.exp_cols).push_back(int(i));
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    try {
      for (std::string x; std::getline(ss, x, ',');) v.push_back(std::stod(x));
    } catch (const std::exception&) {
      throw CaptureError(fmt::format("{}:{}: not a number", file.string(), ln));
    }
    if (v.size() != cols.size()) throw CaptureError(fmt::format("{}:{}: {} values, the header has {}", file.string(), ln, v.size(), cols.size()));
    t.rows[int(v[0])] = v;
  }
  return t;
}

cv::Mat thumbnail_of(const cv::Mat& frame, int width) {
  if (width <= 0 || frame.empty()) return {};
  cv::Mat out;
  const int h = std::max(1, int(std::lround(double(frame.rows) * width / frame.cols)));
  cv::resize(frame, out, cv::Size(width, h), 0, 0, cv::INTER_AREA);
  return out;
}

// FFmpeg where OpenCV has it: the other backends OpenCV would try after it
// fail on a broken file with pages of their own messages that bury ours.
cv::VideoCapture open_video(const fs::path& file) {
  const int api = cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
  cv::VideoCapture cap(file.string(), api);
  if (!cap.isOpened())
    throw CaptureError(file.string() + ": cannot open or decode the video (not a video, an unsupported codec, or damaged)");
  return cap;
}

// Decodes every frame's thumbnail (the video is read sequentially; seeking
// is unreliable across codecs) and keeps those in `keep`. The frame
// position after each read shows frames the decoder jumped over; the
// container's count, frames missing at the end.
// `keep_of(fps, stated count)` says which frames to keep once the video is
// open (null: all); each kept frame goes to `kept(index, thumbnail)` as it
// is decoded, so a long video is never held.
using KeepFn = std::function<std::vector<int>(double fps, int stated)>;
using KeptFn = std::function<void(int frame, cv::Mat&& thumbnail)>;
VideoCheck decode_video(const fs::path& file, const KeepFn& keep_of, double* fps_out, int width, const KeptFn& kept,
                        const std::function<void(int, int)>& progress) {
  DecoderLog log;
  cv::VideoCapture cap = open_video(file);
  const double fps = cap.get(cv::CAP_PROP_FPS);
  if (fps_out) *fps_out = fps;
  VideoCheck check;
  check.file = file;
  check.stated = std::max(0, int(cap.get(cv::CAP_PROP_FRAME_COUNT)));
  std::set<int> keep;
  if (keep_of) {
    const std::vector<int> k = keep_of(fps, check.stated);
    keep.insert(k.begin(), k.end());
  }
  cv::Mat frame;
  int i = 0, consumed = 0;  // frames decoded; frames the decoder has gone through
  for (;; log.at_frame(i)) {
    if (!cap.read(frame) || frame.empty()) break;
    if (!keep_of || keep.count(i)) kept(i, thumbnail_of(frame, width));
    ++i;
    const int position = int(std::lround(cap.get(cv::CAP_PROP_POS_FRAMES)));
    if (position > consumed + 1) {  // a backend without positions reports 0 or -1: no gaps seen
      if (check.first_bad < 0) check.first_bad = consumed;
      check.skipped += position - consumed - 1;
    }
    consumed = std::max(consumed + 1, position);
    if (progress) progress(i, std::max(check.stated, i));
  }
  if (i == 0) throw CaptureError(file.string() + ": no frame could be decoded" +
                                 (log.errors() ? " (the decoder: " + log.first_message() + ")" : std::string()));
  check.decoded = i;
  check.decode_errors = log.errors(), check.first_error_frame = log.first_frame(), check.first_error = log.first_message();
  if (check.stated > consumed && check.first_bad < 0) check.first_bad = consumed;
  return check;
}

}  // namespace

std::string VideoCheck::describe() const {
  std::string s = fmt::format("{}: {} of {} frames decoded", file.string(), decoded, stated > 0 ? std::to_string(stated) : "?");
  if (skipped) s += fmt::format(" ({} skipped inside)", skipped);
  if (first_bad >= 0) s += fmt::format("; the first frame missing is {}", first_bad);
  if (decode_errors)
    s += fmt::format("; {} decoder error{}, the first while reading frame {}: {}", decode_errors, decode_errors == 1 ? "" : "s",
                     first_error_frame, first_error);
  return s;
}

namespace {

// Where ingested frames go: the sink, or the result's frames; at most
// max_frames of them (0: all).
struct FrameEmitter {
  IngestResult& r;
  const FrameSink& sink;
  int max_frames = 0, emitted = 0;
  bool full() const { return max_frames > 0 && emitted >= max_frames; }
  void emit(CaptureFrame&& f) {
    if (full()) return;
    ++emitted;
    if (sink) sink(std::move(f));
    else r.frames.push_back(std::move(f));
  }
};

// A plain video: frames only. The kept frames follow from the rate and the
// count the container states; one that states none is decoded whole first
// (its thumbnails held), as the count is known only at its end.
void ingest_video(const fs::path& path, const IngestOptions& o, const std::function<void(int, int)>& progress, FrameEmitter& out) {
  double fps = 0;
  std::map<int, cv::Mat> held;
  bool stated = false;
  const auto keep_of = [&](double f, int count) -> std::vector<int> {
    if (!(f > 0)) throw CaptureError(path.string() + ": the video does not state its frame rate");
    stated = count > 0;
    if (!stated) return {};
    return resample_frames(count, f, o.fps);
  };
  const auto frame_of = [&](int i, cv::Mat&& thumb) {
    CaptureFrame f;
    f.subject = path.stem().string();
    f.source_frame = i, f.time = i / fps, f.thumbnail = std::move(thumb);
    return f;
  };
  const VideoCheck check = decode_video(path, keep_of, &fps, o.thumbnail_width, [&](int i, cv::Mat&& thumb) {
    if (stated) out.emit(frame_of(i, std::move(thumb)));
    else held[i] = std::move(thumb);
  }, progress);
  out.r.source_frames = check.decoded;
  if (!check.intact()) {
    if (o.strict) throw CaptureError(check.describe());
    out.r.damaged.push_back(check);
  }
  if (!stated)
    for (int i : resample_frames(out.r.source_frames, fps, o.fps)) out.emit(frame_of(i, std::move(held[i])));
}

// Frame i's coarse positions and displacement (from the detailed positions
// or the capture's own per-frame displacement) on the capture's topology.
void read_frame_geometry(const CaptureInfo& c, const fs::path& folder, int i, const TriMesh& topology, CaptureFrame& f) {
  const size_t nv = topology.n_vertices();
  f.coarse = read_positions(c, c.coarse, i, nv);
  if (!c.detailed.empty()) {
    f.displacement = normal_displacement(topology, f.coarse, read_positions(c, c.detailed, i, nv));
  } else if (!c.displacement.empty()) {
    const fs::path file = folder / frame_file(c.displacement, i);
    if (!fs::exists(file)) throw CaptureError(fmt::format("{}: frame {}: {} is missing", (folder / "capture.yaml").string(), i, file.string()));
    const auto d = read_npy_f32(file);
    if (d.size() != nv) throw CaptureError(fmt::format("{}: frame {}: {} values for {} vertices", file.string(), i, d.size(), nv));
    f.displacement = Eigen::Map<const Eigen::VectorXf>(d.data(), Eigen::Index(d.size())).cast<double>();
  }
}

// One capture folder: its topology (the same in every folder), each kept
// frame paired with its meshes and handed on as it is decoded. The checks
// come at the video's end: a video that decodes short fails the ingest,
// frames handed on before included.
void ingest_folder(const fs::path& folder, const IngestOptions& o, const std::function<void(int, int)>& progress, FrameEmitter& out) {
  IngestResult& r = out.r;
  const CaptureInfo c = read_capture_info(folder);
  const bool has_geometry = !c.coarse.empty();
  if (has_geometry) {
    MeshReadOptions ro;
    TriMesh topo = read_mesh(folder / c.topology, ro);
    if (r.topology.n_vertices() == 0) {
      r.topology = topo;
      r.expression_names = c.expression_names;
    } else if (topo.n_vertices() != r.topology.n_vertices() || topo.n_faces() != r.topology.n_faces()) {
      throw CaptureError((folder / c.topology).string() + ": topology differs from the first capture's");
    }
  }
  const std::optional<WeightsTable> weights = c.weights.empty() ? std::nullopt : std::optional<WeightsTable>(read_weights(c));
  const std::vector<int> keep = resample_frames(c.frames, c.fps, o.fps);
  const VideoCheck check = decode_video(folder / c.video, [&](double, int) { return keep; }, nullptr, o.thumbnail_width,
                                        [&](int i, cv::Mat&& thumb) {
    if (out.full()) return;
    CaptureFrame f;
    f.subject = c.subject, f.source_frame = i, f.time = i / c.fps, f.thumbnail = std::move(thumb), f.age = c.age;
    if (has_geometry) read_frame_geometry(c, folder, i, r.topology, f);
    if (weights) weights->apply(f);
    out.emit(std::move(f));
  }, progress);
  // A capture's frames pair with its meshes by index: a skipped frame
  // would shift every later one.
  if (!check.complete()) throw CaptureError(check.describe() + " (a capture folder's frames pair with its meshes by index)");
  if (!check.intact()) {  // every frame there, some patched over by the decoder: the pairing holds
    if (o.strict) throw CaptureError(check.describe());
    r.damaged.push_back(check);
  }
  if (check.decoded != c.frames)
    throw CaptureError(fmt::format("{}: the video has {} frames, capture.yaml says {}", (folder / c.video).string(), check.decoded,
                                   c.frames));
  r.source_frames += check.decoded;
}

}  // namespace

IngestResult ingest_capture(const fs::path& path, const IngestOptions& o, const std::function<void(int, int)>& progress,
                            const FrameSink& sink) {
  IngestResult r;
  FrameEmitter out{r, sink, o.max_frames};
  if (fs::is_regular_file(path)) {
    ingest_video(path, o, progress, out);
    return r;
  }
  for (const fs::path& folder : capture_folders(path)) ingest_folder(folder, o, progress, out);
  return r;
}

}  // namespace furrow
