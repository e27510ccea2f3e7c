#include "nodes/values/face_frame_value.h"

#include <fmt/format.h>

#include <cmath>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "base/io/image_codec.h"
#include "graph/api/registry.h"
#include "base/geometry/mesh_arrays.h"
#include "graph/api/types/matrix.h"

namespace furrow {

void FaceFrameValue::serialize(BinaryWriter& w) const {
  w.str(frame.subject);
  w.i64(frame.source_frame);
  w.f64(frame.time);
  const cv::Mat& t = frame.thumbnail;
  w.i64(t.rows), w.i64(t.cols), w.i64(t.empty() ? 0 : t.channels());
  if (!t.empty()) {
    cv::Mat c = t.isContinuous() ? t : t.clone();
    w.pod_array(c.data, size_t(c.total() * c.elemSize()));
  }
  write_eigen(w, stacked_of(frame.coarse));  // stacked, as face_frame 1 has always stored it
  write_eigen(w, frame.displacement);
  write_eigen(w, frame.identity);
  write_eigen(w, frame.expression);
  write_eigen(w, fit_identity);
  write_eigen(w, fit_expression);
  w.f64(fit_rms);
  w.f64(frame.age);  // face_frame 2
}

void FaceFrameValue::hash(Hasher& h) const {
  BinaryWriter w;
  serialize(w);
  h.add(w.data());
}

size_t FaceFrameValue::byte_size() const {
  return sizeof(*this) + frame.thumbnail.total() * frame.thumbnail.elemSize() +
         size_t(frame.coarse.size() + frame.displacement.size() + frame.identity.size() + frame.expression.size()) * 8;
}

std::vector<std::filesystem::path> FaceFrameValue::export_to(const std::filesystem::path& p) const {
  auto stem = p;
  stem.replace_extension();
  std::vector<std::filesystem::path> files;
  if (!frame.thumbnail.empty()) {
    const cv::Mat t = frame.thumbnail.isContinuous() ? frame.thumbnail : frame.thumbnail.clone();
    const std::filesystem::path f = stem.string() + ".png";
    write_file_atomic(f, encode_png(t.data, t.cols, t.rows, t.channels(), t.depth() == CV_16U ? 16 : 8));
    files.push_back(f);
  }
  nlohmann::ordered_json j;
  j["subject"] = frame.subject;
  j["source_frame"] = frame.source_frame;
  j["time"] = frame.time;
  if (std::isfinite(frame.age)) j["age"] = frame.age;
  j["vertices"] = frame.coarse.rows();
  auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  if (frame.identity.size()) j["identity"] = vec(frame.identity);
  if (frame.expression.size()) j["expression"] = vec(frame.expression);
  if (fit_identity.size()) j["fit_identity"] = vec(fit_identity), j["fit_expression"] = vec(fit_expression), j["fit_rms"] = fit_rms;
  const std::filesystem::path f = stem.string() + ".json";
  write_file_atomic(f, j.dump(2) + "\n");
  files.push_back(f);
  return files;
}

std::string FaceFrameValue::summary() const {
  return fmt::format("face frame {} #{} t={:.3f}s, {} vertices{}", frame.subject, frame.source_frame, frame.time,
                     frame.coarse.rows(), fit_identity.size() ? fmt::format(", fitted rms {:.4g}", fit_rms) : "");
}

static ValueTypeInfo face_frame_info() {
  return {FaceFrameValue::kType, 2, "one capture frame: time, thumbnail, coarse positions, displacement, weights, fit, age",
          [](BinaryReader& r, uint32_t version) -> ValuePtr {
            auto v = std::make_shared<FaceFrameValue>();
            CaptureFrame& f = v->frame;
            f.subject = r.str();
            f.source_frame = int(r.i64());
            f.time = r.f64();
            const int rows = int(r.i64()), cols = int(r.i64()), ch = int(r.i64());
            if (ch) {
              if (rows <= 0 || cols <= 0 || (ch != 1 && ch != 3)) throw CorruptData("face frame: bad thumbnail shape");
              f.thumbnail = cv::Mat(rows, cols, ch == 1 ? CV_8UC1 : CV_8UC3);
              r.pod_array(f.thumbnail.data, size_t(rows) * size_t(cols) * size_t(ch));
            }
            const Eigen::MatrixXd stacked = read_eigen(r);
            if (stacked.cols() > 1 || stacked.size() % 3) throw CorruptData("face frame: coarse positions are not stacked xyz");
            f.coarse = rows_of(stacked.reshaped());
            f.displacement = read_eigen(r);
            f.identity = read_eigen(r);
            f.expression = read_eigen(r);
            v->fit_identity = read_eigen(r);
            v->fit_expression = read_eigen(r);
            v->fit_rms = r.f64();
            if (version >= 2) f.age = r.f64();
            return v;
          }};
}
FURROW_VALUE_TYPE(face_frame_info);

}  // namespace furrow
