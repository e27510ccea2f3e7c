#include "nodes/modules/learning/learning_values.h"

#include <fmt/format.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "graph/api/registry.h"
#include "nodes/values/face_frame_value.h"

namespace furrow {

namespace {

void write_history(BinaryWriter& w, const std::vector<EpochStats>& h) {
  w.u64(h.size());
  for (const auto& e : h) {
    w.i64(e.epoch);
    w.f64(e.loss), w.f64(e.recon), w.f64(e.kl), w.f64(e.seconds), w.f64(e.samples_per_second);
  }
}

std::vector<EpochStats> read_history(BinaryReader& r) {
  std::vector<EpochStats> h(r.u64());
  for (auto& e : h) {
    e.epoch = int(r.i64());
    e.loss = r.f64(), e.recon = r.f64(), e.kl = r.f64(), e.seconds = r.f64(), e.samples_per_second = r.f64();
  }
  return h;
}

nlohmann::ordered_json history_json(const std::vector<EpochStats>& h) {
  auto a = nlohmann::ordered_json::array();
  for (const auto& e : h)
    a.push_back({{"epoch", e.epoch}, {"loss", e.loss}, {"recon", e.recon}, {"kl", e.kl}, {"seconds", e.seconds},
                 {"samples_per_second", e.samples_per_second}});
  return a;
}

void write_floats(BinaryWriter& w, const Eigen::VectorXf& v) {
  w.u64(uint64_t(v.size()));
  w.bytes(v.data(), size_t(v.size()) * sizeof(float));
}

Eigen::VectorXf read_floats(BinaryReader& r) {
  Eigen::VectorXf v(Eigen::Index(r.u64()));
  r.bytes(v.data(), size_t(v.size()) * sizeof(float));
  return v;
}

std::vector<std::filesystem::path> export_model(const std::filesystem::path& p, const nlohmann::ordered_json& j,
                                                const std::string& weights) {
  auto json = with_default_extension(p, ".json");
  auto bin = json;
  bin.replace_extension(".weights");
  write_file_atomic(json, j.dump(1) + "\n");
  write_file_atomic(bin, weights);
  return {json, bin};
}

}  // namespace

void VaeModelValue::serialize(BinaryWriter& w) const {
  const auto& a = vae.arch;
  w.i64(a.size), w.i64(a.latent), w.i64(a.base_channels), w.i64(a.max_channels);
  w.f64(a.dropout);
  w.str(a.decoder);
  w.u8(a.linear_path ? 1 : 0);
  w.str(vae.encoding.kind);
  w.f64(vae.encoding.range);
  w.f64(vae.encoding.knee);
  w.str(loss);
  w.str(vae.state);
  write_history(w, vae.history);
}

void VaeModelValue::hash(Hasher& h) const {
  BinaryWriter w;
  serialize(w);
  h.add(w.data());
}

std::vector<std::filesystem::path> VaeModelValue::export_to(const std::filesystem::path& p) const {
  const auto& a = vae.arch;
  nlohmann::ordered_json j;
  j["network"] = "furrow VAE (paper Fig. 3)";
  j["size"] = a.size, j["latent"] = a.latent, j["base_channels"] = a.base_channels, j["max_channels"] = a.max_channels;
  j["dropout"] = a.dropout, j["decoder"] = a.decoder, j["linear_path"] = a.linear_path, j["loss"] = loss;
  j["map_encoding"] = {{"kind", vae.encoding.kind}, {"range", vae.encoding.range}, {"knee", vae.encoding.knee}};
  j["weights_format"] = "furrow tensor state 1 (see nodes/stages/learning/torch_state.h)";
  j["history"] = history_json(vae.history);
  return export_model(p, j, vae.state);
}

std::string VaeModelValue::summary() const {
  return fmt::format("VAE {0}×{0} -> {1} latent, {2} loss, {3} epochs", vae.arch.size, vae.arch.latent, loss, vae.history.size());
}

void WenModelValue::serialize(BinaryWriter& w) const {
  const auto& a = wen.arch;
  w.i64(a.inputs), w.i64(a.latent), w.i64(a.hidden), w.i64(a.layers);
  w.f64(a.dropout);
  write_floats(w, wen.feature_mean);
  write_floats(w, wen.feature_sd);
  w.u64(wen.states.size());
  for (const auto& state : wen.states) w.str(state);
  write_history(w, wen.history);
  w.u64(takes_age ? 1 : 0);  // wen_model 3
  // wen_model 4: the novelty model.
  const NoveltyModel& n = novelty;
  w.i64(n.identity_count), w.i64(n.expression_count), w.u64(n.has_age ? 1 : 0);
  write_floats(w, n.mean), write_floats(w, n.sd);
  w.i64(n.expressions.rows());
  write_floats(w, Eigen::Map<const Eigen::VectorXf>(n.expressions.data(), n.expressions.size()));
  w.f64(n.identity_limit), w.f64(n.expression_limit), w.f64(n.age_min), w.f64(n.age_max), w.f64(n.age_margin);
}

void WenModelValue::hash(Hasher& h) const {
  BinaryWriter w;
  serialize(w);
  h.add(w.data());
}

std::vector<std::filesystem::path> WenModelValue::export_to(const std::filesystem::path& p) const {
  const auto& a = wen.arch;
  nlohmann::ordered_json j;
  j["network"] = "furrow WEN (paper section 5.1)";
  j["inputs"] = a.inputs, j["takes_age"] = takes_age, j["latent"] = a.latent, j["hidden"] = a.hidden, j["layers"] = a.layers, j["dropout"] = a.dropout;
  j["feature_mean"] = std::vector<float>(wen.feature_mean.data(), wen.feature_mean.data() + wen.feature_mean.size());
  j["feature_sd"] = std::vector<float>(wen.feature_sd.data(), wen.feature_sd.data() + wen.feature_sd.size());
  j["ensemble"] = wen.states.size();
  j["history"] = history_json(wen.history);
  // Member 0 in NAME.weights (a single network: the whole model), the others
  // in NAME.member<k>.weights.
  auto files = export_model(p, j, wen.states.at(0));
  for (size_t k = 1; k < wen.states.size(); ++k) {
    auto member = files.back();
    member.replace_extension(fmt::format(".member{}.weights", k));
    write_file_atomic(member, wen.states[k]);
    files.push_back(member);
  }
  return files;
}

std::string WenModelValue::summary() const {
  return fmt::format("WEN {} -> {} ({} × {}){}, {} epochs", wen.arch.inputs, wen.arch.latent, wen.arch.layers, wen.arch.hidden,
                     wen.states.size() > 1 ? fmt::format(", ensemble of {}", wen.states.size()) : "", wen.history.size());
}

static ValueTypeInfo vae_info() {
  return {VaeModelValue::kType, 3, "a trained wrinkle VAE (architecture, map scale, weights, training history)",
          [](BinaryReader& r, uint32_t version) -> ValuePtr {
            auto v = std::make_shared<VaeModelValue>();
            auto& a = v->vae.arch;
            a.size = int(r.i64()), a.latent = int(r.i64()), a.base_channels = int(r.i64()), a.max_channels = int(r.i64());
            a.dropout = r.f64();
            a.decoder = r.str();
            a.linear_path = version >= 3 && r.u8() != 0;
            v->vae.encoding.kind = r.str();
            v->vae.encoding.range = r.f64();
            v->vae.encoding.knee = r.f64();
            v->loss = r.str();
            v->vae.state = r.str();
            v->vae.history = read_history(r);
            return v;
          }};
}
FURROW_VALUE_TYPE(vae_info);

static ValueTypeInfo wen_info() {
  return {WenModelValue::kType, 4, "a trained wrinkle embedding network (architecture, feature scaling, weights of each member, history, "
          "whether it takes age, what it was trained on)",
          [](BinaryReader& r, uint32_t version) -> ValuePtr {
            auto v = std::make_shared<WenModelValue>();
            auto& a = v->wen.arch;
            a.inputs = int(r.i64()), a.latent = int(r.i64()), a.hidden = int(r.i64()), a.layers = int(r.i64());
            a.dropout = r.f64();
            v->wen.feature_mean = read_floats(r);
            v->wen.feature_sd = read_floats(r);
            const uint64_t members = version >= 2 ? r.u64() : 1;  // 1: one network
            if (members == 0 || members > 4096) throw CorruptData("WEN ensemble size");
            for (uint64_t k = 0; k < members; ++k) v->wen.states.push_back(r.str());
            v->wen.history = read_history(r);
            if (version >= 3) v->takes_age = r.u64() != 0;
            if (version >= 4) {
              NoveltyModel& n = v->novelty;
              n.identity_count = int(r.i64()), n.expression_count = int(r.i64()), n.has_age = r.u64() != 0;
              n.mean = read_floats(r), n.sd = read_floats(r);
              const int64_t rows = r.i64();
              const Eigen::VectorXf e = read_floats(r);
              if (rows < 0 || n.expression_count < 0 || e.size() != rows * n.expression_count)
                throw CorruptData("WEN novelty model: expression table size");
              n.expressions = Eigen::Map<const Eigen::MatrixXf>(e.data(), rows, n.expression_count);
              n.identity_limit = r.f64(), n.expression_limit = r.f64(), n.age_min = r.f64(), n.age_max = r.f64(), n.age_margin = r.f64();
            }
            return v;
          }};
}
FURROW_VALUE_TYPE(wen_info);

namespace {
std::shared_ptr<const FloatMap> checked_map(const Sequence& maps, size_t i, int size) {
  auto m = maps.item<FloatMap>(i);
  if (!m) throw std::runtime_error(fmt::format("map {}: not a float_map", i));
  if (m->height != m->width || m->channels != 1)
    throw std::runtime_error(fmt::format("map {} is {}×{}×{}; the VAE takes square one-channel maps", i, m->height, m->width, m->channels));
  if (size > 0 && m->height != size) throw std::runtime_error(fmt::format("map {} is {}×{}, map 0 is {}×{}", i, m->height, m->width, size, size));
  return m;
}
}  // namespace

SequenceMapSource::SequenceMapSource(std::shared_ptr<const Sequence> maps) : maps_(std::move(maps)) {
  if (maps_->size() > 0) size_ = checked_map(*maps_, 0, 0)->height;
}

void SequenceMapSource::read(size_t i, float* values, uint8_t* mask) const {
  const auto m = checked_map(*maps_, i, size_);
  std::copy(m->data.begin(), m->data.end(), values);
  if (m->mask.empty()) std::fill_n(mask, m->data.size(), uint8_t(1));
  else std::copy(m->mask.begin(), m->mask.end(), mask);
}

std::shared_ptr<FloatMap> float_map_from(const MapSet& set, size_t index) {
  auto m = std::make_shared<FloatMap>(set.size, set.size, 1);
  const size_t t = set.texels();
  std::copy(set.values.begin() + long(index * t), set.values.begin() + long((index + 1) * t), m->data.begin());
  if (!set.masks.empty()) m->mask.assign(set.masks.begin() + long(index * t), set.masks.begin() + long((index + 1) * t));
  return m;
}

Eigen::VectorXf frame_features(const Value& v, size_t index, const FeatureRecipe& recipe) {
  const auto* f = dynamic_cast<const FaceFrameValue*>(&v);
  if (!f) throw std::runtime_error(fmt::format("frame {}: not a face_frame", index));
  if (f->fit_identity.size() == 0 || f->fit_expression.size() == 0)
    throw std::runtime_error(fmt::format("frame {} ({} source frame {}) has no fitted identity/expression vectors; run bilinear.fit first",
                                         index, f->frame.subject, f->frame.source_frame));
  if (!recipe.age) {
    Eigen::VectorXf x(f->fit_identity.size() + f->fit_expression.size());
    x << f->fit_identity.cast<float>(), f->fit_expression.cast<float>();
    return x;
  }
  double age = recipe.age_override;
  if (!std::isfinite(age)) age = f->frame.age;
  if (!std::isfinite(age)) {
    if (recipe.require_age)
      throw std::runtime_error(fmt::format("frame {} ({} source frame {}) has no age: give the capture an 'age:' in its "
                                           "capture.yaml, or train with age_input: off",
                                           index, f->frame.subject, f->frame.source_frame));
    age = kDefaultAge;
  }
  // Identity, then age (a trait of the subject, like identity), then the
  // expression: wen.interpolate swaps expressions as the vector's tail.
  Eigen::VectorXf x(f->fit_identity.size() + 1 + f->fit_expression.size());
  x << f->fit_identity.cast<float>(), float(age), f->fit_expression.cast<float>();
  return x;
}

bool every_frame_has_an_age(const Sequence& frames) {
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto* f = dynamic_cast<const FaceFrameValue*>(frames.at(i).get());
    if (!f || !std::isfinite(f->frame.age)) return false;
  }
  return frames.size() > 0;
}

}  // namespace furrow

namespace furrow {

Eigen::MatrixXf frame_feature_rows(const Sequence& frames, const FeatureRecipe& recipe) {
  Eigen::MatrixXf x;
  for (size_t i = 0; i < frames.size(); ++i) {
    const Eigen::VectorXf f = frame_features(*frames.at(i), i, recipe);
    if (i == 0) x.resize(Eigen::Index(frames.size()), f.size());
    if (f.size() != x.cols()) throw std::runtime_error(fmt::format("frame {} has {} weights, frame 0 has {}", i, f.size(), x.cols()));
    x.row(Eigen::Index(i)) = f.transpose();
  }
  return x;
}

}  // namespace furrow
