#pragma once
// The "face_frame" value: one ingested capture frame (time, thumbnail, coarse
// positions, displacement, true weights) plus, once fitted, the bilinear
// model's identity/expression vectors and the fit residual.
#include <cmath>

#include "graph/api/value.h"
#include "nodes/stages/capture/capture.h"

namespace furrow {

struct FaceFrameValue final : Value {
  CaptureFrame frame;
  Eigen::VectorXd fit_identity, fit_expression;  // empty until fitted
  double fit_rms = NAN;

  static constexpr const char* kType = "face_frame";  // the name registered, declared and shown

  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override;
  // NAME.png (thumbnail) and NAME.json (time, subject, weights)
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

}  // namespace furrow
