#pragma once
// The "vae_model" and "wen_model" values (trained networks as plain bytes:
// no libtorch here) and the conversions the learning nodes share.
#include <Eigen/Dense>
#include <limits>

#include "nodes/values/float_map.h"
#include "graph/api/types/sequence.h"
#include "graph/api/value.h"
#include "nodes/stages/learning/map_set.h"
#include "nodes/stages/learning/map_source.h"
#include "nodes/stages/learning/vae_training.h"
#include "nodes/stages/learning/input_novelty.h"
#include "nodes/stages/learning/wen.h"

namespace furrow {

struct VaeModelValue final : Value {
  TrainedVae vae;
  std::string loss;  // what it was trained with, for reports
  static constexpr const char* kType = "vae_model";  // the name registered, declared and shown
  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override { return sizeof(*this) + vae.state.size(); }
  // NAME.json (architecture, map scale, training history) and NAME.weights.
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

struct WenModelValue final : Value {
  TrainedWen wen;
  // Whether the WEN takes the subject's age as an input (frame_features:
  // between identity and expression); WENs trained before there were ages do not.
  bool takes_age = false;
  // What the WEN was trained on, to tell an input outside it (wen.predict's
  // novelty); empty for WENs trained before it was kept.
  NoveltyModel novelty;
  static constexpr const char* kType = "wen_model";  // the name registered, declared and shown
  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override {
    size_t n = sizeof(*this);
    for (const auto& s : wen.states) n += s.size();
    return n;
  }
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

// A seq<float_map> read a map at a time (frames that stay in the cache are
// loaded when read, and let go): what training walks through. Maps must be
// square, one channel, all the size of map 0: checked for map 0 on
// construction and for each map as it is read, errors naming the map.
// read_maps(source, 0, source.count()) gives the whole sequence as a MapSet.
class SequenceMapSource final : public MapSource {
 public:
  explicit SequenceMapSource(std::shared_ptr<const Sequence> maps);
  size_t count() const override { return maps_->size(); }
  int size() const override { return size_; }
  void read(size_t i, float* values, uint8_t* mask) const override;

 private:
  std::shared_ptr<const FloatMap> checked(size_t i) const;
  std::shared_ptr<const Sequence> maps_;
  int size_ = 0;
};
std::shared_ptr<FloatMap> float_map_from(const MapSet& set, size_t index);

// The age a prediction uses for a frame whose capture gives none (and the
// generator's reference age).
constexpr double kDefaultAge = 35;

// How a frame becomes the WEN's input.
struct FeatureRecipe {
  bool age = false;  // [identity, age, expression] rather than [identity, expression]
  // The age to use instead of the frame's own (NaN: the frame's, or
  // kDefaultAge where the frame has none). `require_age`: a frame without
  // an age is an error (training: every sample must say what it learns from).
  double age_override = std::numeric_limits<double>::quiet_NaN();
  bool require_age = false;
};

// The WEN's input for a fitted frame (throws when the frame is not fitted).
Eigen::VectorXf frame_features(const Value& face_frame, size_t index_for_messages, const FeatureRecipe& recipe = {});
// One row of frame_features per frame of a seq<face_frame>.
Eigen::MatrixXf frame_feature_rows(const Sequence& frames, const FeatureRecipe& recipe = {});
// Whether every frame of the sequence has an age.
bool every_frame_has_an_age(const Sequence& frames);

}  // namespace furrow
