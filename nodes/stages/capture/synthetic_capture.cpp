#include "nodes/stages/capture/synthetic_capture.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <opencv2/videoio.hpp>
#include <random>

#include "base/io/npy.h"
#include "nodes/stages/mesh_io/obj_writer.h"
#include "nodes/stages/render/render.h"
#include "nodes/stages/video/video_encoding.h"
#include "nodes/stages/wrinkles/skin_layout.h"

namespace furrow {
namespace fs = std::filesystem;

Eigen::MatrixXd capture_performances(const FaceModel& model, const SyntheticCaptureOptions& o) {
  std::vector<int> singles;
  if (o.expressions.empty()) {
    for (int e = 0; e < model.n_expressions(); ++e) singles.push_back(e);
  } else {
    for (auto& name : o.expressions) {
      const int e = model.expression_index(name);
      if (e < 0) throw std::invalid_argument("synthetic capture: the face model has no expression '" + name + "'");
      singles.push_back(e);
    }
  }
  std::vector<Eigen::VectorXd> rows;
  auto unit = [&](int e) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(model.n_expressions());
    w[e] = 1;
    return w;
  };
  for (int e : singles) rows.push_back(unit(e));
  if (o.bilateral)
    for (int e : singles) {
      const std::string& name = model.expression_names[size_t(e)];
      if (name.size() < 2 || name.compare(name.size() - 2, 2, "_L") != 0) continue;
      const int r = model.expression_index(name.substr(0, name.size() - 2) + "_R");
      if (r >= 0 && std::find(singles.begin(), singles.end(), r) != singles.end()) rows.push_back(unit(e) + unit(r));
    }
  for (const std::string& g : o.gestures) {
    try {
      rows.push_back(expression_from_entry(model, g));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("synthetic capture: gesture '" + g + "': " + e.what());
    }
  }
  Eigen::MatrixXd out(Eigen::Index(rows.size()), model.n_expressions());
  for (size_t i = 0; i < rows.size(); ++i) out.row(Eigen::Index(i)) = rows[i].transpose();
  return out;
}

Eigen::MatrixXd expression_trajectory(const FaceModel& model, const SyntheticCaptureOptions& o, uint64_t subject_seed) {
  const Eigen::MatrixXd pool = capture_performances(model, o);
  const int count = int(pool.rows());
  const int frames = std::max(1, int(std::lround(o.seconds * o.fps)));
  const int keys = int(std::ceil(o.seconds / o.keyframe_interval)) + 2;
  std::mt19937_64 rng(subject_seed);
  std::uniform_real_distribution<double> uni(0, 1);
  // Keyframe targets; the first is neutral.
  std::vector<Eigen::VectorXd> targets(size_t(keys), Eigen::VectorXd::Zero(model.n_expressions()));
  auto draw = [&] { return pool.row(Eigen::Index(size_t(uni(rng) * double(count)) % size_t(count))).transpose(); };
  if (o.protocol == "session") {
    // Like a capture session's script: the subject goes through every
    // performance of the pool in a shuffled order, then again in another;
    // some keyframes blend in a second, random one. Every subject thus
    // performs everything (a model can learn each one's wrinkles), where
    // random draws leave most expressions unseen for most subjects.
    int k0 = 1;
    for (const std::string& entry : o.opening) {
      if (k0 >= keys) break;
      try {
        targets[size_t(k0++)] = o.max_weight * expression_from_entry(model, entry);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("synthetic capture: opening '" + entry + "': " + e.what());
      }
    }
    std::vector<int> order;
    for (int k = k0; k < keys && count > 0; ++k) {
      if (order.empty()) {
        for (int i = 0; i < count; ++i) order.push_back(i);
        for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[size_t(uni(rng) * double(i)) % i]);
      }
      targets[size_t(k)] = o.max_weight * (0.5 + 0.5 * uni(rng)) * pool.row(order.back()).transpose();
      order.pop_back();
      for (int a = 1; a < o.max_active; ++a)
        if (uni(rng) < 0.3) targets[size_t(k)] += o.max_weight * 0.5 * uni(rng) * draw();  // may stack on the same one
    }
  } else if (o.protocol == "random") {
    // Independent random targets; about a third return to neutral.
    for (int k = 1; k < keys && count > 0; ++k) {
      if (uni(rng) < 0.3) continue;
      const int active = 1 + int(uni(rng) * std::max(1, o.max_active));
      for (int a = 0; a < std::min(active, o.max_active); ++a) targets[size_t(k)] += o.max_weight * (0.5 + 0.5 * uni(rng)) * draw();
    }
  } else {
    throw std::invalid_argument("synthetic capture: protocol '" + o.protocol + "' is neither 'session' nor 'random'");
  }
  Eigen::MatrixXd w(frames, model.n_expressions());
  for (int i = 0; i < frames; ++i) {
    const double t = i / o.fps / o.keyframe_interval;
    const int k = std::min(int(t), keys - 2);
    double s = std::clamp(t - k, 0.0, 1.0);
    s = s * s * (3 - 2 * s);  // ease in and out between targets
    w.row(i) = ((1 - s) * targets[size_t(k)] + s * targets[size_t(k + 1)]).transpose();
  }
  return w;
}

namespace {

// One capture session: a folder of frames of one subject at one age.
struct Session {
  std::string folder, subject;
  Eigen::VectorXd w_id;
  double age = kReferenceAge;
  uint64_t trajectory_seed = 0;
};

void write_session(const fs::path& root, const FaceModel& model, const SyntheticCaptureOptions& o, const Session& session,
                   const SkinLayout& layout, const RenderOptions& ro, const std::function<void()>& frame_done) {
  const fs::path dir = root / session.folder;
  fs::create_directories(dir / "coarse");
  fs::create_directories(dir / "detailed");
  const Eigen::VectorXd& w_id = session.w_id;
  const Eigen::MatrixX3d neutral = identity_face(model, w_id);
  const SubjectTraits traits = subject_traits(w_id, o.wrinkles.subject_variation, session.age);
  const Eigen::MatrixXd traj = expression_trajectory(model, o, session.trajectory_seed);
  const int frames = int(traj.rows());
  write_obj(dir / "topology.obj", mesh_with_positions(model.neutral, neutral));

  CaptureInfo info;
  info.folder = dir, info.subject = session.subject, info.fps = o.fps, info.frames = frames, info.units = model.units;
  info.face_model = o.face_model_reference.empty() ? model.name : o.face_model_reference;
  info.coarse = "coarse/%06d.npy", info.detailed = "detailed/%06d.npy", info.weights = "weights.csv";
  info.expression_names = model.expression_names;
  info.age = session.age;

  cv::VideoWriter video;
  try {
    video = open_mjpeg_writer(dir / info.video, o.fps, cv::Size(o.video_width, o.video_height));
  } catch (const std::runtime_error& e) {
    throw CaptureError(e.what());
  }
  std::ofstream csv(dir / "weights.csv");
  csv << "frame";
  for (Eigen::Index k = 0; k < w_id.size(); ++k) csv << ",id_" << k;
  for (auto& e : model.expression_names) csv << ",exp_" << e;
  csv << "\n";
  for (int i = 0; i < frames; ++i) {
    const Eigen::VectorXd w_exp = traj.row(i).transpose();
    const Eigen::MatrixX3d coarse = expression_face(model, w_id, w_exp);
    const Eigen::VectorXd disp = strain_wrinkles(model.neutral, neutral, coarse, o.wrinkles, traits, nullptr, layout,
                                                 expression_face(model, Eigen::VectorXd(), w_exp));
    const Eigen::MatrixX3d detailed = displace_along_normals(model.neutral, coarse, disp);
    using RowsF = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;  // .npy C order: x y z per row
    const RowsF cf = coarse.cast<float>(), df = detailed.cast<float>();
    const std::vector<size_t> shape{model.n_vertices(), 3};
    write_npy(dir / fmt::format("coarse/{:06d}.npy", i), shape, cf.data());
    write_npy(dir / fmt::format("detailed/{:06d}.npy", i), shape, df.data());
    csv << i;
    for (Eigen::Index k = 0; k < w_id.size(); ++k) csv << fmt::format(",{}", w_id[k]);
    for (Eigen::Index k = 0; k < w_exp.size(); ++k) csv << fmt::format(",{}", w_exp[k]);
    csv << "\n";
    video.write(render_mesh(mesh_with_positions(model.neutral, detailed), ro));
    if (frame_done) frame_done();
  }
  video.release();
  csv.close();
  if (!csv) throw CaptureError((dir / "weights.csv").string() + ": write failed");
  write_capture_info(info, dir / "capture.yaml");
}

}  // namespace

void write_synthetic_captures(const fs::path& root, const FaceModel& model, const Eigen::MatrixXd& identities,
                              const SyntheticCaptureOptions& o, const std::function<void(int, int)>& progress) {
  if (identities.rows() < 1) throw std::invalid_argument("synthetic capture: no subjects");
  if (!o.ages.empty() && Eigen::Index(o.ages.size()) != identities.rows())
    throw std::invalid_argument(fmt::format("synthetic capture: {} ages for {} subjects", o.ages.size(), identities.rows()));
  if (o.sessions < 1 || o.sessions > 26) throw std::invalid_argument(fmt::format("synthetic capture: {} sessions (1 to 26)", o.sessions));
  const SkinLayout layout = skin_layout(model);
  fs::create_directories(root);
  // Sessions share the subject's seconds: the frame budget stays the same.
  SyntheticCaptureOptions per_session = o;
  per_session.seconds = o.seconds / o.sessions;
  const int frames = std::max(1, int(std::lround(per_session.seconds * o.fps)));
  const int total = frames * int(identities.rows()) * o.sessions;
  int done = 0;
  // One camera for every subject and frame, framed on the model's neutral.
  RenderOptions ro;
  ro.width = o.video_width, ro.height = o.video_height, ro.supersample = 2;
  ro.camera = frame_mesh(model.neutral, {0, 0, 1}, 20, 1.1, double(o.video_width) / o.video_height);
  std::vector<std::string> folders;
  for (Eigen::Index s = 0; s < identities.rows(); ++s)
    for (int k = 0; k < o.sessions; ++k) {
      Session session;
      session.subject = fmt::format("s{:02d}", s);
      // One folder per session, s00a, s00b, ...: each its own capture of the
      // same person (capture.yaml's subject), so the fit takes one identity
      // for them and a held-out person is held out with all of them.
      session.folder = o.sessions == 1 ? session.subject : session.subject + char('a' + k);
      session.w_id = identities.row(s).transpose();
      const double base = o.ages.empty() ? o.age : o.ages[size_t(s)];
      session.age = std::clamp(base + (k - 0.5 * (o.sessions - 1)) * o.session_years, 10.0, 95.0);
      session.trajectory_seed = o.seed * 7919 + uint64_t(s) * uint64_t(o.sessions) + uint64_t(k);
      write_session(root, model, per_session, session, layout, ro, [&] {
        if (progress) progress(++done, total);
      });
      folders.push_back(session.folder);
    }
  std::ofstream index(root / "captures.yaml");
  index << "# synthetic captures written by furrow\nsubjects: [";
  for (size_t i = 0; i < folders.size(); ++i) index << (i ? ", " : "") << folders[i];
  index << "]\n";
}

}  // namespace furrow
