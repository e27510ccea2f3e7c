// The learning stages: network shapes, the loss terms against hand-computed
// and closed-form values, training that lowers the loss, checkpoint resume
// that ends where an uninterrupted run ends, determinism, save/load, the
// WEN, and Table 1's statistics.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <random>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "graph/api/registry.h"
#include "graph/store/cache.h"
#include "learning_fixtures.h"
#include "nodes/modules/learning/learning_values.h"
#include "nodes/stages/learning/adjoint_transposed_conv.h"
#include "nodes/stages/learning/bernoulli_rows.h"
#include "nodes/stages/learning/channel_sums.h"
#include "nodes/stages/learning/evaluation.h"
#include "nodes/stages/learning/fused_adam.h"
#include "nodes/stages/learning/input_novelty.h"
#include "nodes/stages/learning/map_encoding.h"
#include "nodes/stages/learning/map_losses.h"
#include "nodes/stages/learning/principal_components.h"
#include "nodes/stages/learning/rank_group.h"
#include "nodes/stages/learning/shared_memory_sum.h"
#include "nodes/stages/learning/torch_state.h"
#include "nodes/stages/learning/vae_network.h"
#include "nodes/stages/learning/vae_training.h"
#include "nodes/stages/learning/wen.h"
#include "nodes/values/face_frame_value.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::stripe_maps;
using furrow::test::TempDir;
using furrow::test::tiny_vae;
namespace fs = std::filesystem;

TEST(Vae, ShapesThroughTheNetworkAtSeveralSizes) {
  for (int size : {8, 64, 128, 256}) {
    VaeArchitecture a;  // the paper's network: its output goes through tanh
    a.linear_path = false;
    a.size = size;
    a.latent = 16;
    a.base_channels = 2;
    a.max_channels = 8;
    EXPECT_EQ(a.depth(), int(std::log2(size)) - 2);
    VaeNet net(a);
    net->train();
    const auto out = net->forward(torch::randn({3, 1, size, size}));
    EXPECT_EQ(out.reconstruction.sizes(), (std::vector<int64_t>{3, 1, size, size})) << size;
    EXPECT_EQ(out.mu.sizes(), (std::vector<int64_t>{3, 16})) << size;
    EXPECT_EQ(out.logvar.sizes(), (std::vector<int64_t>{3, 16})) << size;
    EXPECT_LE(out.reconstruction.abs().max().item<float>(), 1.f);  // tanh
  }
  VaeArchitecture resize;
  resize.size = 64, resize.latent = 4, resize.base_channels = 2, resize.max_channels = 4, resize.decoder = "resize";
  EXPECT_EQ(VaeNet(resize)->decode(torch::zeros({2, 4})).sizes(), (std::vector<int64_t>{2, 1, 64, 64}));
  VaeArchitecture bad;
  bad.size = 96;
  EXPECT_THROW(check_architecture(bad), std::invalid_argument);
}

TEST(FusedAdam, TakesLibtorchsAdamStepsAndKeepsItsState) {
  // Two copies of a small network, two parameter groups at different rates
  // (as the VAE's linear path), 30 steps on the same gradients: the same
  // parameters and moments to float rounding, and the same step counts.
  auto make = [] {
    torch::manual_seed(3);
    return torch::nn::Sequential(torch::nn::Linear(5, 7), torch::nn::Tanh(), torch::nn::Linear(7, 2));
  };
  torch::nn::Sequential a = make(), b = make();
  auto groups = [](torch::nn::Sequential& n) {
    std::vector<torch::optim::OptimizerParamGroup> g;
    g.emplace_back(n[0]->parameters(), std::make_unique<torch::optim::AdamOptions>(1e-2));
    g.emplace_back(n[2]->parameters(), std::make_unique<torch::optim::AdamOptions>(3e-3));
    return g;
  };
  torch::optim::Adam reference(groups(a), torch::optim::AdamOptions(1e-2));
  FusedAdam fused(groups(b), torch::optim::AdamOptions(1e-2));
  const torch::Tensor x = torch::randn({16, 5}), y = torch::randn({16, 2});
  for (int step = 0; step < 30; ++step) {
    for (auto [net, opt] : {std::pair<torch::nn::Sequential*, torch::optim::Optimizer*>{&a, &reference}, {&b, &fused}}) {
      opt->zero_grad();
      ((*net)->forward(x) - y).pow(2).mean().backward();
      opt->step();
    }
  }
  const auto pa = a->parameters(), pb = b->parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) {
    EXPECT_LT((pa[i] - pb[i]).abs().max().item<float>(), 1e-5f) << i;
    EXPECT_GT((pa[i] - make()->parameters()[i]).abs().max().item<float>(), 1e-2f) << i;  // they did move
    const auto& sa = static_cast<torch::optim::AdamParamState&>(*reference.state().at(c10::guts::to_string(pa[i].unsafeGetTensorImpl())));
    const auto& sb = static_cast<torch::optim::AdamParamState&>(*fused.state().at(c10::guts::to_string(pb[i].unsafeGetTensorImpl())));
    EXPECT_EQ(sa.step(), 30);
    EXPECT_EQ(sb.step(), 30);
    EXPECT_LT((sa.exp_avg() - sb.exp_avg()).abs().max().item<float>(), 1e-6f) << i;
    EXPECT_LT((sa.exp_avg_sq() - sb.exp_avg_sq()).abs().max().item<float>(), 1e-7f) << i;
  }
  FusedAdam decaying(b->parameters(), torch::optim::AdamOptions(1e-2).weight_decay(0.1));
  EXPECT_THROW(decaying.step(), std::invalid_argument);
}

TEST(Vae, ParameterCountOfASmallArchitectureByHand) {
  // Size 8 (one strided layer), latent 4, 2 channels: conv 1->2 k5 (50 + 2),
  // BN 2 (4), mu and logvar 32->4 (132 each), 4->32 (160), BN 2 (4),
  // transposed conv 2->1 k5 (50 + 1). bench/vae_vs_pytorch.py checks the
  // Python network against this count.
  VaeArchitecture a;
  a.size = 8, a.latent = 4, a.base_channels = 2, a.max_channels = 8, a.linear_path = false;
  EXPECT_EQ(vae_parameter_count(a), 52 + 4 + 132 + 132 + 160 + 4 + 51);
}

TEST(Vae, TheAdjointTransposedConvolutionIsLibtorchsOneWithItsGradients) {
  // The decoder's layer (k5, stride 2, padding 2, output padding 1) and two
  // other shapes, on non-square inputs: the same initial parameters from the
  // same seed, the same output and the same gradients for input, weight and
  // bias, to float rounding of values of order 1-100.
  struct Shape {
    int in, out, k, stride, pad, out_pad, h, w;
  };
  for (const Shape& c : {Shape{3, 5, 5, 2, 2, 1, 6, 9}, Shape{4, 2, 3, 2, 1, 1, 5, 4}, Shape{2, 3, 4, 2, 1, 0, 7, 3}}) {
    const auto o = torch::nn::ConvTranspose2dOptions(c.in, c.out, c.k).stride(c.stride).padding(c.pad).output_padding(c.out_pad);
    torch::manual_seed(7);
    torch::nn::ConvTranspose2d reference(o);
    torch::manual_seed(7);
    AdjointConvTranspose2d adjoint(o);
    ASSERT_TRUE(torch::equal(reference->weight, adjoint->weight));
    ASSERT_TRUE(torch::equal(reference->bias, adjoint->bias));
    const torch::Tensor x0 = torch::randn({2, c.in, c.h, c.w});
    const torch::Tensor x1 = x0.clone().requires_grad_(), x2 = x0.clone().requires_grad_();
    const torch::Tensor y1 = reference->forward(x1), y2 = adjoint->forward(x2);
    ASSERT_EQ(y1.sizes(), y2.sizes());
    EXPECT_LT((y1 - y2).abs().max().item<float>(), 1e-5f);
    const torch::Tensor g = torch::randn(y1.sizes());
    (y1 * g).sum().backward();
    (y2 * g).sum().backward();
    EXPECT_LT((x1.grad() - x2.grad()).abs().max().item<float>(), 1e-4f);
    EXPECT_LT((reference->weight.grad() - adjoint->weight.grad()).abs().max().item<float>(), 1e-4f);
    EXPECT_LT((reference->bias.grad() - adjoint->bias.grad()).abs().max().item<float>(), 1e-4f);
    EXPECT_GT(adjoint->weight.grad().abs().max().item<float>(), 0.1f);  // a gradient that could differ
  }
  EXPECT_THROW(AdjointConvTranspose2d(torch::nn::ConvTranspose2dOptions(2, 2, 3).groups(2)), std::invalid_argument);
}

TEST(Losses, EdgeWeightMatchesAHandComputedCase) {
  // 3×3 map, row-major:   0 1 3 / 0 0 0 / 2 2 2, the centre texel masked out.
  auto truth = torch::tensor({0.f, 1.f, 3.f, 0.f, 0.f, 0.f, 2.f, 2.f, 2.f}).view({1, 1, 3, 3});
  auto mask = torch::ones({1, 1, 3, 3});
  mask[0][0][1][1] = 0;
  const auto w = edge_weight(truth, mask, 10.0);
  // G = max(|right − here|, |below − here|), a difference counting only when
  // both its texels are valid.
  auto expect = [&](int y, int x, double g) { EXPECT_NEAR(w[0][0][y][x].item<float>(), std::log(10.0 * g + 1), 1e-6) << y << "," << x; };
  expect(0, 0, 1);  // right |1−0| = 1, below |0−0| = 0
  expect(0, 1, 2);  // right |3−1| = 2, below is the masked centre
  expect(0, 2, 3);  // no right, below |0−3| = 3
  expect(1, 0, 2);  // right is masked, below |2−0| = 2
  EXPECT_EQ(w[0][0][1][1].item<float>(), 0.f);  // masked texels weigh nothing
  expect(1, 2, 2);  // below |2−0| = 2
  expect(2, 0, 0);  // flat last row
  expect(2, 2, 0);
}

TEST(Losses, MaskedL1AndKlAgainstClosedForms) {
  auto truth = torch::tensor({1.f, 2.f, 3.f, 4.f}).view({1, 1, 2, 2});
  auto pred = torch::tensor({1.5f, 2.f, 0.f, 4.f}).view({1, 1, 2, 2});
  auto mask = torch::tensor({1.f, 1.f, 0.f, 1.f}).view({1, 1, 2, 2});
  EXPECT_NEAR(masked_l1(pred, truth, mask).item<float>(), 0.5 / 3, 1e-6);  // the masked |3| does not count
  // KL(N(mu, s^2) || N(0,1)) = log(1/s) + (s^2 + mu^2)/2 − 1/2, summed over dimensions.
  auto mu = torch::tensor({0.5f, -1.f}).view({1, 2});
  auto s = torch::tensor({0.8f, 2.f}).view({1, 2});
  const double want = (std::log(1 / 0.8) + (0.64 + 0.25) / 2 - 0.5) + (std::log(1 / 2.0) + (4 + 1) / 2.0 - 0.5);
  EXPECT_NEAR(kl_divergence(mu, torch::log(s * s)).item<float>(), want, 1e-5);
  EXPECT_NEAR(kl_divergence(torch::zeros({4, 3}), torch::zeros({4, 3})).item<float>(), 0.f, 1e-7);
}

TEST(MapEncoding, AsinhIsLinearBelowTheKneeAndInvertible) {
  MapSet m;
  m.size = 2;
  m.values = {0.001f, -0.001f, 0.04f, 9.f};
  m.masks = {1, 1, 1, 0};  // the masked 9 is not the largest value
  const MapEncoding e = fit_map_encoding(m, "asinh");
  EXPECT_NEAR(e.range, 0.04, 1e-9);
  EXPECT_NEAR(e.knee, std::sqrt((1e-6 + 1e-6 + 0.0016) / 3), 1e-9);  // RMS of the valid texels
  EXPECT_NEAR(e.encode(double(0.04f)), 1.0, 1e-12);
  EXPECT_NEAR(e.encode(-double(0.04f)), -1.0, 1e-12);
  const double slope = 1 / (e.knee * std::asinh(e.range / e.knee));
  EXPECT_NEAR(e.encode(1e-6), slope * 1e-6, 1e-9);  // linear near zero
  for (double v : {-0.03, -1e-4, 0.0, 2e-3, 0.035}) EXPECT_NEAR(e.decode(e.encode(v)), v, 1e-12);
  // Beyond ±1 (a network output past the deepest training furrow) asinh's
  // inverse would grow exponentially: decoding stops at the range.
  EXPECT_NEAR(e.decode(3.0), e.range, 1e-12);
  EXPECT_NEAR(e.decode(-50.0), -e.range, 1e-12);
  const MapEncoding lin = fit_map_encoding(m, "linear");
  EXPECT_NEAR(lin.encode(0.02), 0.5, 1e-6);
  EXPECT_THROW(fit_map_encoding(m, "log"), std::invalid_argument);
}

TEST(PrincipalComponents, RecoverAPlantedSubspaceItsSpreadAndItsMean) {
  // Rows = mean + 3·a·e0 + 0.5·b·e1 with a, b of unit variance: two directions,
  // standard deviations 3 and 0.5.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0, 1);
  const int n = 400, t = 50;
  Eigen::VectorXd e0 = Eigen::VectorXd::Zero(t), e1 = Eigen::VectorXd::Zero(t), mean(t);
  for (int i = 0; i < t; ++i) e0[i] = std::sin(0.3 * i), e1[i] = std::cos(0.7 * i), mean[i] = 0.1 * i;
  e0.normalize(), e1 -= e1.dot(e0) * e0, e1.normalize();
  std::vector<double> a(n), b(n);
  for (int r = 0; r < n; ++r) a[size_t(r)] = n01(rng), b[size_t(r)] = n01(rng);
  auto standardise = [](std::vector<double>& v) {
    double m = 0, s = 0;
    for (double x : v) m += x;
    m /= double(v.size());
    for (double& x : v) x -= m, s += x * x;
    s = std::sqrt(s / double(v.size() - 1));
    for (double& x : v) x /= s;
  };
  standardise(a), standardise(b);
  double ab = 0;  // b uncorrelated with a over the rows: the axes are then e0, e1 exactly
  for (int r = 0; r < n; ++r) ab += a[size_t(r)] * b[size_t(r)];
  for (int r = 0; r < n; ++r) b[size_t(r)] -= ab / double(n - 1) * a[size_t(r)];
  standardise(b);
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows(n, t);
  for (int r = 0; r < n; ++r) rows.row(r) = (mean + 3 * a[size_t(r)] * e0 + 0.5 * b[size_t(r)] * e1).cast<float>().transpose();
  const PrincipalComponents pc = principal_components(rows, 10);
  ASSERT_EQ(pc.sd.size(), 2);  // no variance elsewhere: the rest is dropped
  EXPECT_NEAR(pc.sd[0], 3.0, 1e-3);
  EXPECT_NEAR(pc.sd[1], 0.5, 1e-3);
  EXPECT_NEAR(std::abs(pc.directions.col(0).cast<double>().dot(e0)), 1.0, 1e-5);
  EXPECT_NEAR(std::abs(pc.directions.col(1).cast<double>().dot(e1)), 1.0, 1e-5);
  EXPECT_LT((pc.mean.cast<double>() - mean).cwiseAbs().maxCoeff(), 1e-4);
  // Strided to 100 rows: the same plane (its axes turn a little: a and b
  // are not exactly uncorrelated over a subset).
  const PrincipalComponents few = principal_components(rows, 10, 100);
  ASSERT_EQ(few.sd.size(), 2);
  for (const Eigen::VectorXd& e : {e0, e1}) EXPECT_NEAR((few.directions.cast<double>().transpose() * e).norm(), 1.0, 1e-5);
  EXPECT_THROW(principal_components(rows.topRows(1), 3), std::invalid_argument);
}

TEST(Vae, ALinearPathStartsAtThePrincipalComponentsReconstruction) {
  // Stripe maps are amp·sin(0.8y + phase): a rank-2 family, so a linear path
  // with 8 latents reconstructs them before any real training; the paper's
  // network after the same single, negligible step does not.
  const MapSet maps = stripe_maps(12, 16, 3);
  VaeTrainOptions o = tiny_vae(16);
  o.epochs = 1, o.learning_rate = 1e-9, o.arch.dropout = 0, o.map_encoding = "linear";
  auto worst_error = [&](const TrainedVae& v) {
    const std::vector<float> back = vae_decode(v, vae_encode(v, maps));
    double worst = 0;
    for (size_t i = 0; i < back.size(); ++i) worst = std::max(worst, double(std::abs(back[i] - maps.values[i])));
    return worst;
  };
  const double plain = worst_error(train_vae(maps, o));
  o.arch.linear_path = true;
  const TrainedVae linear = train_vae(maps, o);
  EXPECT_LT(worst_error(linear), 1e-4);  // amplitudes up to 0.05
  EXPECT_GT(plain, 100 * worst_error(linear));
  // The architecture survives the model value's serialization.
  VaeModelValue v;
  v.vae = linear;
  BinaryWriter w;
  v.serialize(w);
  BinaryReader r(w.data());
  test::load_all_nodes();
  const auto back = std::dynamic_pointer_cast<const VaeModelValue>(Registry::global().deserialize("vae_model", 3, r));
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->vae.arch.linear_path);
}

TEST(Vae, ALinearPathDecodesNothingDeeperThanTheDeepestTrainingMap) {
  // The linear path's output has no tanh: a latent far outside the training
  // codes must still decode within the training maps' range.
  const MapSet maps = stripe_maps(12, 16, 3);
  VaeTrainOptions o = tiny_vae(16);
  o.arch.linear_path = true, o.arch.dropout = 0, o.epochs = 1;
  const TrainedVae v = train_vae(maps, o);
  const Eigen::MatrixXf far = 50 * vae_encode(v, maps);
  float deepest = 0;
  for (float x : vae_decode(v, far)) deepest = std::max(deepest, std::abs(x));
  EXPECT_LE(deepest, v.encoding.range * 1.0001);
  EXPECT_GT(deepest, 0.5 * v.encoding.range);  // and it does reach out: the clamp, not a collapse
}

TEST(Vae, TrainingLowersTheLossAndIsDeterministic) {
  const MapSet maps = stripe_maps(12, 16, 3);
  VaeTrainOptions o = tiny_vae(16);
  o.epochs = 25;
  o.learning_rate = 3e-3;
  o.arch.dropout = 0;
  const TrainedVae a = train_vae(maps, o);
  ASSERT_EQ(a.history.size(), 25u);
  EXPECT_LT(a.history.back().recon, 0.5 * a.history.front().recon);
  EXPECT_NEAR(a.encoding.range, 0.05, 0.01);  // the largest |value| of the maps
  const TrainedVae b = train_vae(maps, o);
  EXPECT_EQ(a.state, b.state);  // same seed, same thread count: the same weights
  o.seed = 8;
  EXPECT_NE(train_vae(maps, o).state, a.state);
  // Encode/decode shapes and units.
  const Eigen::MatrixXf z = vae_encode(a, maps);
  EXPECT_EQ(z.rows(), 12);
  EXPECT_EQ(z.cols(), 8);
  const std::vector<float> back = vae_decode(a, z);
  ASSERT_EQ(back.size(), maps.values.size());
  EXPECT_EQ(LoadedVae(a).decode(z), back);  // restored once (the real-time path): the same maps
  for (float v : back) ASSERT_LE(std::abs(v), a.encoding.range * 1.0001);  // tanh's ±1, decoded
}

namespace {
// Counts what training reads.
class CountingSource final : public MapSource {
 public:
  explicit CountingSource(const MapSource& inner) : inner_(inner) {}
  size_t count() const override { return inner_.count(); }
  int size() const override { return inner_.size(); }
  void read(size_t i, float* v, uint8_t* m) const override {
    ++reads;
    inner_.read(i, v, m);
  }
  mutable std::atomic<size_t> reads{0};

 private:
  const MapSource& inner_;
};
}  // namespace

TEST(Vae, StreamedTrainingReadsEachMapOncePerEpochAndLearnsWhatTheInMemoryOneLearns) {
  test::load_all_nodes();
  const MapSet maps = stripe_maps(12, 16, 3);
  VaeTrainOptions o = tiny_vae(16);
  o.arch.linear_path = true;
  o.epochs = 4;
  const TrainedVae in_memory = train_vae(maps, o);
  // The maps as a foreach leaves them: one cache entry each, and the list.
  TempDir dir;
  DiskCache cache(dir.path / "cache");
  std::vector<Key> keys;
  for (size_t i = 0; i < maps.count(); ++i) {
    keys.push_back(Key{42, i + 1});
    cache.store(keys.back(), *float_map_from(maps, i), "test", "maps");
  }
  cache.store_frames(Key{42, 1000}, "float_map", keys, "test", "maps");
  auto seq = value_cast<Sequence>(cache.load(Key{42, 1000}));
  ASSERT_TRUE(seq && seq->references_only(cache.root()));
  const SequenceMapSource streamed(seq);
  CountingSource counted(streamed);
  const TrainedVae from_cache = train_vae(counted, o);
  EXPECT_EQ(from_cache.state, in_memory.state);
  // The encoding's pass, the principal components' sample (all 12 here), then
  // one read per map per epoch: nothing is read twice, nothing kept.
  EXPECT_EQ(counted.reads.load(), 12u + 12u + 4u * 12u);
  EXPECT_EQ(vae_encode(from_cache, streamed), vae_encode(in_memory, maps));
}

TEST(Vae, AMapOfAnotherSizeHalfwayThroughTheSetIsNamed) {
  const MapSet maps = stripe_maps(10, 16, 4), small = stripe_maps(1, 8, 4);
  std::vector<ValuePtr> items;
  for (size_t i = 0; i < maps.count(); ++i) items.push_back(i == 6 ? ValuePtr(float_map_from(small, 0)) : ValuePtr(float_map_from(maps, i)));
  const SequenceMapSource source(std::make_shared<Sequence>("float_map", std::move(items)));
  VaeTrainOptions o = tiny_vae(16);
  try {
    train_vae(source, o);
    FAIL() << "a map of 8×8 among 16×16 trained";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("map 6 is 8×8, map 0 is 16×16"), std::string::npos) << e.what();
  }
}

TEST(Vae, LatentsDoNotDependOnTheThreadSettingsTheCallerLeft) {
  // A node's thread inherits whatever libtorch and OpenBLAS settings earlier
  // work left (measured: the WEN's targets differed between a cold demo run
  // and a warm one); inference pins its own.
  const MapSet maps = stripe_maps(32, 64, 3);
  VaeTrainOptions o;
  o.arch.size = 64;
  o.epochs = 1;
  o.arch.dropout = 0;
  o.arch.linear_path = false;
  o.kl_weight = 1, o.kl_warmup = 0, o.learning_rate = 1e-4;
  const TrainedVae v = train_vae(maps, o);
  using BlasSetter = void (*)(int);
  const auto set_blas = reinterpret_cast<BlasSetter>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  const int torch_before = torch::get_num_threads();
  torch::set_num_threads(4);
  if (set_blas) set_blas(4);
  const Eigen::MatrixXf many = vae_encode(v, maps);
  const std::vector<float> many_back = vae_decode(v, many);
  torch::set_num_threads(1);
  if (set_blas) set_blas(1);
  const Eigen::MatrixXf one = vae_encode(v, maps);
  const std::vector<float> one_back = vae_decode(v, one);
  torch::set_num_threads(torch_before);
  EXPECT_TRUE(many == one) << "largest difference " << (many - one).cwiseAbs().maxCoeff();
  EXPECT_TRUE(many_back == one_back);
}

TEST(Vae, ATrainingIsDeterministicWhileOtherThreadsBuildNetworks) {
  // Inference elsewhere (another node's encode) builds networks, which draws
  // from libtorch's process-wide generator; a training's draws must not move.
  const MapSet maps = stripe_maps(10, 16, 4);
  VaeTrainOptions o = tiny_vae(16);
  o.arch.dropout = 0.2;  // dropout masks are drawn every batch
  const TrainedVae alone = train_vae(maps, o);
  std::atomic<bool> stop{false};
  std::thread other([&] {
    while (!stop) vae_encode(alone, maps);
  });
  const TrainedVae busy = train_vae(maps, o);
  stop = true;
  other.join();
  EXPECT_EQ(busy.state, alone.state);
}

TEST(Vae, AnInterruptedTrainingResumesToTheSameWeights) {
  TempDir d;
  const MapSet maps = stripe_maps(10, 16, 5);
  VaeTrainOptions o = tiny_vae(16);
  o.epochs = 4;
  const TrainedVae straight = train_vae(maps, o);
  TrainingHooks stop;
  stop.checkpoint_dir = d.path / "ckpt";
  int epochs_seen = 0;
  stop.on_epoch = [&](const EpochStats& e) { epochs_seen = e.epoch; };
  stop.check_cancelled = [&] {
    if (epochs_seen == 2) throw std::runtime_error("interrupted");
  };
  EXPECT_THROW(train_vae(maps, o, stop), std::runtime_error);
  ASSERT_TRUE(fs::exists(d.path / "ckpt" / "vae.ckpt"));
  TrainingHooks resume;
  resume.checkpoint_dir = d.path / "ckpt";
  int first_epoch = 0;
  resume.on_epoch = [&](const EpochStats& e) {
    if (!first_epoch) first_epoch = e.epoch;
  };
  const TrainedVae resumed = train_vae(maps, o, resume);
  EXPECT_EQ(first_epoch, 3);  // it went on after the checkpointed epoch 2
  ASSERT_EQ(resumed.history.size(), 4u);
  EXPECT_EQ(resumed.state, straight.state);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(resumed.history[i].loss, straight.history[i].loss) << "epoch " << i + 1;
}

TEST(Vae, ANanLossStopsWithAnErrorAndKeepsTheLastGoodCheckpoint) {
  TempDir d;
  MapSet maps = stripe_maps(8, 16, 9);
  VaeTrainOptions o = tiny_vae(16);
  o.epochs = 2;
  o.map_range = 0.05;
  TrainingHooks h;
  h.checkpoint_dir = d.path;
  train_vae(maps, o, h);
  const auto good = fs::last_write_time(d.path / "vae.ckpt");
  maps.values[3 * 16 + 5] = NAN;  // a valid texel
  o.epochs = 4;
  try {
    train_vae(maps, o, h);
    ADD_FAILURE() << "no error for a NaN loss";
  } catch (const TrainingError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("epoch 3, batch "), std::string::npos) << m;
    EXPECT_NE(m.find("not a number"), std::string::npos) << m;
    EXPECT_NE(m.find("checkpoint of epoch 2 is kept"), std::string::npos) << m;
  }
  EXPECT_EQ(fs::last_write_time(d.path / "vae.ckpt"), good);
}

TEST(Vae, ModelValueRoundTripsThroughItsSerialization) {
  test::load_all_nodes();
  const MapSet maps = stripe_maps(6, 16, 11);
  VaeModelValue v;
  v.vae = train_vae(maps, tiny_vae(16));
  v.loss = "edge";
  BinaryWriter w;
  v.serialize(w);
  BinaryReader r(w.data());
  auto back = std::dynamic_pointer_cast<const VaeModelValue>(Registry::global().deserialize("vae_model", 3, r));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->vae.state, v.vae.state);
  EXPECT_EQ(back->content_key(), v.content_key());
  EXPECT_EQ(vae_encode(back->vae, maps), vae_encode(v.vae, maps));
  // A state for another architecture is refused, naming the tensor.
  TrainedVae other = v.vae;
  other.arch.latent = 9;
  EXPECT_THROW(vae_encode(other, maps), std::runtime_error);
}

TEST(Wen, LearnsALinearMapAndIsDeterministic) {
  const int n = 120;
  Eigen::MatrixXf x, z;
  test::linear_wen_data(x, z, n);
  WenTrainOptions o = test::small_wen();
  o.arch.dropout = 0.2;
  o.epochs = 30;
  const TrainedWen w = train_wen(x, z, o);
  EXPECT_LT(w.history.back().loss, 0.45 * w.history.front().loss);
  const Eigen::MatrixXf p = wen_predict(w, x);
  EXPECT_EQ(p.rows(), n);
  EXPECT_EQ(p.cols(), 4);
  EXPECT_LT((p - z).norm() / z.norm(), 0.5);
  // Restored once (the real-time path): the same numbers for the same batch,
  // and a row at a time to float rounding (a batch of one sums in another order).
  const LoadedWen loaded(w);
  EXPECT_EQ(loaded.predict(x), p);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(loaded.predict(x.row(i)).isApprox(p.row(i), 1e-5f)) << "row " << i;
  EXPECT_EQ(train_wen(x, z, o).states, w.states);
  EXPECT_THROW(train_wen(x, z.topRows(10), o), std::invalid_argument);
}

// A frame as the WEN's input: [identity, age, expression] for a WEN that
// takes age, the age the frame's capture gave, an override, or the default
// where the frame has none; training refuses a frame without one.
TEST(Wen, AFramesAgeSitsBetweenIdentityAndExpressionAndRoundTripsWithTheModel) {
  test::load_all_nodes();
  FaceFrameValue f;
  f.fit_identity = Eigen::Vector2d(1, 2);
  f.fit_expression = Eigen::Vector3d(3, 4, 5);
  EXPECT_EQ(frame_features(f, 0).size(), 5);  // without age, as every WEN before
  FeatureRecipe with_age;
  with_age.age = true;
  Eigen::VectorXf x = frame_features(f, 0, with_age);
  ASSERT_EQ(x.size(), 6);
  EXPECT_FLOAT_EQ(x[2], float(kDefaultAge));  // the frame has no age
  EXPECT_FLOAT_EQ(x[3], 3.f);
  f.frame.age = 61;
  EXPECT_FLOAT_EQ(frame_features(f, 0, with_age)[2], 61.f);
  with_age.age_override = 20;
  EXPECT_FLOAT_EQ(frame_features(f, 0, with_age)[2], 20.f);
  FeatureRecipe training;
  training.age = training.require_age = true;
  f.frame.age = std::numeric_limits<double>::quiet_NaN();
  f.frame.subject = "s03";
  try {
    frame_features(f, 7, training);
    ADD_FAILURE() << "a frame without an age trained";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("s03"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("age"), std::string::npos) << e.what();
  }
  // The model says whether it takes age, through its serialization.
  WenModelValue w;
  w.wen.arch.inputs = 6;
  w.wen.states = {"x"};
  w.takes_age = true;
  BinaryWriter out;
  w.serialize(out);
  BinaryReader in(out.data());
  auto back = std::dynamic_pointer_cast<const WenModelValue>(Registry::global().deserialize("wen_model", 4, in));
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->takes_age);
  EXPECT_EQ(back->content_key(), w.content_key());
}

// What the WEN was trained on, and inputs outside it: an identity 3 SD out
// on every component, an expression combination never trained, an age past
// the trained range are each named; the training rows themselves and a new
// identity of the training spread are not.
TEST(Novelty, NamesAnIdentityAnExpressionAndAnAgeOutsideTheTrainingAndNotTheTrainingItself) {
  std::mt19937_64 rng(3);
  std::normal_distribution<float> n01(0, 1);
  const int n = 600, k_id = 8, k_exp = 4;
  // Expressions: one of four single expressions at a random intensity.
  Eigen::MatrixXf x(n, k_id + 1 + k_exp);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < k_id; ++k) x(i, k) = n01(rng);
    x(i, k_id) = 20 + float(i % 61);  // ages 20..80
    x.row(i).tail(k_exp).setZero();
    x(i, k_id + 1 + i % k_exp) = 0.2f + 0.8f * float((i / k_exp) % 10) / 9.f;
  }
  const Eigen::VectorXf mean = x.colwise().mean().transpose();
  const Eigen::VectorXf sd = ((x.rowwise() - mean.transpose()).array().square().colwise().mean()).sqrt().transpose();
  const NoveltyModel m = fit_novelty(x, k_id, true, mean, sd);
  int warned = 0;
  for (int i = 0; i < n; ++i) warned += score_novelty(m, x.row(i).transpose()).unusual;
  EXPECT_EQ(warned, 0);
  Eigen::VectorXf usual = x.row(5).transpose();
  for (int k = 0; k < k_id; ++k) usual[k] = n01(rng);
  EXPECT_FALSE(score_novelty(m, usual).unusual) << score_novelty(m, usual).why;
  Eigen::VectorXf far = usual;
  for (int k = 0; k < k_id; ++k) far[k] = mean[k] + (k % 2 ? -3.f : 3.f) * sd[k];
  const Novelty id = score_novelty(m, far);
  EXPECT_TRUE(id.unusual);
  EXPECT_NEAR(id.identity, 3.0, 0.01);
  EXPECT_NE(id.why.find("identity"), std::string::npos) << id.why;
  Eigen::VectorXf combo = usual;
  combo.tail(k_exp).setConstant(1.f);  // every expression at once: never trained
  const Novelty e = score_novelty(m, combo);
  EXPECT_TRUE(e.unusual);
  EXPECT_NE(e.why.find("expression"), std::string::npos) << e.why;
  Eigen::VectorXf old = usual;
  old[k_id] = 95;
  const Novelty a = score_novelty(m, old);
  EXPECT_TRUE(a.unusual);
  EXPECT_NEAR(a.age_outside, 15, 1e-4);
  EXPECT_NE(a.why.find("age"), std::string::npos) << a.why;
  EXPECT_FALSE(score_novelty(NoveltyModel{}, far).unusual) << "a WEN trained before novelty was kept warns of nothing";
}

// Calibrated on a test split that strays further than the training did (an
// identity spread twice the training's): before, part of it warns; after,
// at most 1%, while a face 6 SD out on every component still warns and the
// limits only ever widen.
TEST(Novelty, CalibrationOnTheTestSplitLeavesAtMostOnePercentWarning) {
  std::mt19937_64 rng(4);
  std::normal_distribution<float> n01(0, 1);
  const int k_id = 6, k_exp = 3;
  auto rows = [&](int n, float spread) {
    Eigen::MatrixXf x(n, k_id + k_exp);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < k_id; ++k) x(i, k) = spread * n01(rng);
      x.row(i).tail(k_exp).setZero();
      x(i, k_id + i % k_exp) = 0.3f + 0.7f * float((i / k_exp) % 8) / 7.f;
    }
    return x;
  };
  const Eigen::MatrixXf train = rows(300, 1), test = rows(400, 2.0f);
  const Eigen::VectorXf mean = train.colwise().mean().transpose();
  const Eigen::VectorXf sd = ((train.rowwise() - mean.transpose()).array().square().colwise().mean()).sqrt().transpose();
  NoveltyModel m = fit_novelty(train, k_id, false, mean, sd);
  const double identity_limit = m.identity_limit, expression_limit = m.expression_limit;
  const double before = calibrate_novelty(m, test);
  EXPECT_GT(before, 0.01) << "the wider test split warned before";
  int warned = 0;
  for (Eigen::Index i = 0; i < test.rows(); ++i) warned += score_novelty(m, test.row(i).transpose()).unusual;
  EXPECT_LE(warned, 4) << "of 400";
  EXPECT_GE(m.identity_limit, identity_limit);
  EXPECT_GE(m.expression_limit, expression_limit);
  Eigen::VectorXf far = test.row(0).transpose();
  for (int k = 0; k < k_id; ++k) far[k] = mean[k] + (k % 2 ? -6.f : 6.f) * sd[k];
  EXPECT_TRUE(score_novelty(m, far).unusual) << score_novelty(m, far).why;
  // A calibration split like the training itself changes nothing.
  NoveltyModel same = fit_novelty(train, k_id, false, mean, sd);
  calibrate_novelty(same, rows(300, 1));
  EXPECT_LE(same.identity_limit, identity_limit * 1.2);
  EXPECT_THROW(calibrate_novelty(same, Eigen::MatrixXf::Zero(3, 2)), std::invalid_argument);
}

TEST(Evaluation, TheStreamedMedianMatchesTheSortedOneOnAMillionErrors) {
  // Log-normal errors spanning five decades, fed in uneven chunks.
  std::mt19937_64 rng(5);
  std::lognormal_distribution<double> d(std::log(1e-4), 2.5);
  std::vector<float> truth(1000001, 0.f), pred(truth.size());
  for (auto& p : pred) p = float(d(rng));
  ErrorAccumulator a;
  for (size_t lo = 0; lo < pred.size(); lo += 77777) {
    const size_t n = std::min<size_t>(77777, pred.size() - lo);
    a.add(truth.data() + lo, pred.data() + lo, nullptr, n);
  }
  std::vector<float> sorted = pred;
  std::nth_element(sorted.begin(), sorted.begin() + 500000, sorted.end());
  const ErrorStats s = a.result();
  EXPECT_EQ(s.texels, pred.size());
  EXPECT_NEAR(s.median / double(sorted[500000]), 1.0, 1.2e-4);
  EXPECT_EQ(s.max, double(*std::max_element(pred.begin(), pred.end())));
}

TEST(Evaluation, ErrorStatisticsInsideTheMask) {
  MapSet t;
  t.size = 2;
  t.values = {0, 1, 2, 3, 10, 10, 10, 10};
  t.masks = {1, 1, 1, 0, 1, 1, 0, 0};
  const std::vector<float> p = {1, 1, 0, 100, 10, 14, 0, 0};
  std::vector<float> err;
  const ErrorStats s = map_errors(t, p, &err);
  // Valid errors: 1, 0, 2, 0, 4.
  EXPECT_EQ(s.texels, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 7.0 / 5);
  EXPECT_NEAR(s.sd, std::sqrt((1 + 0 + 4 + 0 + 16) / 5.0 - 1.96), 1e-12);
  EXPECT_NEAR(s.median, 1.0, 1.2e-4);  // read off a histogram bin (see ErrorAccumulator)
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_EQ(err[3], 0.f);  // masked: no error counted
  EXPECT_THROW(map_errors(t, {1, 2}), std::invalid_argument);
}

// The learning stages are a module loaded on first use
// (nodes/adapters/builtin_module.cpp declares its types): what it declares must be
// exactly what it registers, or a graph would find a type only after
// something else loaded the module.
TEST(LearningModule, DeclaresExactlyTheTypesItRegisters) {
  Registry& r = builtin_registry();
  ASSERT_TRUE(r.loaded_modules().empty()) << "nothing has named a learning type yet";
  const std::vector<std::string> declared = r.node_type_names();  // built-in and declared, nothing loaded
  r.load_lazy_modules();
  EXPECT_EQ(r.loaded_modules(), (std::vector<std::string>{"video", "learning"}));  // every module, in declaration order
  std::vector<std::string> registered;
  for (const NodeType* t : r.nodes()) registered.push_back(t->spec.type());
  EXPECT_EQ(registered, declared);
  for (const char* v : {"vae_model", "wen_model"}) EXPECT_TRUE(r.has_value_type(v)) << v;
  EXPECT_NE(r.library_versions().count("libtorch"), 0u);
}

TEST(LearningModule, LoadsWhenACacheEntryOfItsTypeIsRead) {
  Registry& r = builtin_registry();
  ASSERT_TRUE(r.loaded_modules().empty());
  EXPECT_EQ(r.value_type_version("vae_model"), 3u);
  EXPECT_EQ(r.loaded_modules(), std::vector<std::string>{"learning"});
}

// Two processes training data-parallel, each on half of every batch: both
// end with the same weights, bit for bit, and their loss curve is the one
// process's on the same batches but for the order of floating-point sums.
// Batch norm takes the whole batch's statistics (SharedBatchNorm), dropout
// and the VAE's noise are drawn for the whole batch and each rank takes its
// rows, so nothing else differs: measured, every epoch's loss within 1e-7
// of one process's (relative), with dropout on; bounded here at 1e-4.
// With `through` "gloo" the ranks sum as ranks on several machines do.
std::vector<double> two_ranks(const std::string& what, const TempDir& d, const std::string& through = "") {
  const fs::path out = d.path / what;
  const std::string store = (d.path / (what + ".store")).string();
  const std::string rank = std::string(FURROW_RANK_BIN) + " " + what + " '" + store + "' ";
  const std::string log = (d.path / (what + ".log")).string();
  const std::string both = "(" + rank + "0 2 '" + out.string() + "0' " + through + " & " + rank + "1 2 '" + out.string() + "1' " + through +
                           " & wait) > '" + log + "' 2>&1";
  EXPECT_EQ(std::system(both.c_str()), 0) << test::read_text(log);
  const std::string state0 = test::read_text(out.string() + "0"), state1 = test::read_text(out.string() + "1");
  EXPECT_FALSE(state0.empty()) << test::read_text(log);
  EXPECT_EQ(state0, state1) << what;  // one gradient sum, one optimizer step: the same weights on every rank
  std::istringstream losses(test::read_text(out.string() + "0.loss"));
  std::vector<double> ranked;
  for (double x; losses >> x;) ranked.push_back(x);
  return ranked;
}

void expect_close(const std::vector<double>& ranked, const std::vector<EpochStats>& alone, double tolerance,
                  const char* what) {  // per epoch
  ASSERT_EQ(ranked.size(), alone.size());
  for (size_t e = 0; e < ranked.size(); ++e) {
    EXPECT_NEAR(ranked[e], alone[e].loss, tolerance * alone[e].loss) << what << " epoch " << e + 1;
    std::printf("%s epoch %zu: 2 ranks %.9g, alone %.9g (relative difference %.2g)\n", what, e + 1, ranked[e], alone[e].loss,
                std::abs(ranked[e] / alone[e].loss - 1));
  }
  EXPECT_LT(ranked.back(), 0.99 * ranked.front()) << what;  // and it learns
}

TEST(DataParallel, TwoRanksTrainTheVaeAsOneProcessOnTheWholeBatchButForFloatingPointOrder) {
  TempDir d;
  const std::vector<double> ranked = two_ranks("vae", d);
  expect_close(ranked, train_vae(stripe_maps(12, 16, 3), test::two_rank_vae()).history, 1e-4, "vae");
}

TEST(DataParallel, TwoRanksTrainTheWenAsOneProcessOnTheWholeBatchButForFloatingPointOrder) {
  TempDir d;
  const std::vector<double> ranked = two_ranks("wen", d);
  Eigen::MatrixXf x, z;
  test::linear_wen_data(x, z);
  expect_close(ranked, train_wen(x, z, test::two_rank_wen()).history, 1e-4, "wen");
}

// Ranks on several machines sum through Gloo (TCP) instead of shared
// memory: the same path run here on one machine gives the same training,
// the sums in another order.
TEST(DataParallel, TwoRanksThroughGlooTrainAsThroughSharedMemory) {
  TempDir d;
  const std::vector<double> ranked = two_ranks("vae", d, "gloo");
  expect_close(ranked, train_vae(stripe_maps(12, 16, 3), test::two_rank_vae()).history, 1e-4, "vae through gloo");
}

// The sum itself, on a network without batch norm: two ranks (threads here,
// each its own Gloo group member through one FileStore), each with the
// gradient of its share's mean loss, weighted by its share and summed, give
// the gradient of the whole batch's mean loss, to float rounding.
TEST(DataParallel, TheRanksGradientSumIsTheWholeBatchsGradient) {
  TempDir d;
  torch::manual_seed(5);
  const torch::Tensor x = torch::randn({7, 5}), y = torch::randn({7, 3});
  torch::nn::Linear whole(5, 3);
  torch::nn::functional::mse_loss(whole->forward(x), y).backward();
  std::vector<torch::Tensor> got(2);
  auto rank = [&](int r) {
    torch::nn::Linear net(5, 3);
    {
      torch::NoGradGuard no_grad;
      net->weight.copy_(whole->weight), net->bias.copy_(whole->bias);
    }
    DataParallel p;
    p.ranks = 2, p.rank = r, p.rendezvous = (d.path / "grad.store").string();
    RankGroup group(p);
    const auto [lo, hi] = rank_share(7, r, 2);
    torch::nn::functional::mse_loss(net->forward(x.slice(0, lo, hi)), y.slice(0, lo, hi)).backward();
    std::vector<double> terms{double(hi - lo)};
    group.sum_gradients(*net, double(hi - lo) / 7.0, terms);
    EXPECT_NEAR(terms[0], (9.0 + 16.0) / 7.0, 1e-12);  // the shares' sizes 3 and 4, weighted
    got[size_t(r)] = net->weight.grad().clone();
  };
  std::thread a(rank, 0), b(rank, 1);
  a.join(), b.join();
  EXPECT_TRUE(torch::allclose(got[0], whole->weight.grad(), 1e-5, 1e-6)) << got[0] << whole->weight.grad();
  EXPECT_TRUE(torch::equal(got[0], got[1]));
}

// Every row range of the fast draw is bernoulli_'s own bits for those rows,
// and the generator goes on exactly where bernoulli_ leaves it.
TEST(BernoulliRows, AreBernoullisBitsForThoseRowsAndLeaveTheGeneratorWhereItLeavesIt) {
  const std::vector<std::vector<int64_t>> shapes{{7, 1000}, {6, 3, 5, 4}, {5}};
  for (const auto& shape : shapes)
    for (const double p : {0.8, 0.5, 0.0, 1.0})
      for (const auto& [first, rows] : std::vector<std::pair<int64_t, int64_t>>{{0, shape[0]}, {0, 2}, {2, 3}, {shape[0] - 1, 1}, {1, 0}}) {
        at::Generator library = training_generator(11), fast = training_generator(11);
        (void)torch::randn({3}, library), (void)torch::randn({3}, fast);  // a generator part-way through its stream
        const torch::Tensor whole = torch::empty(shape).bernoulli_(p, library);
        const torch::Tensor mine = bernoulli_rows(fast, p, shape, first, rows);
        ASSERT_TRUE(torch::equal(mine, whole.narrow(0, first, rows)))
            << "shape " << shape.size() << "-d, p " << p << ", rows " << first << "+" << rows;
        EXPECT_TRUE(torch::equal(torch::rand({64}, library), torch::rand({64}, fast))) << "the generators parted after the draw";
      }
}

// The per-channel sums against a plain double loop over the elements; a
// channel range writes only its channels.
TEST(ChannelSums, MatchAPlainLoopForRowsAndForChannelsAlongARow) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2, 3);
  for (const auto& [n, c, s] : std::vector<std::tuple<int64_t, int64_t, int64_t>>{{3, 5, 37}, {4, 6, 1}, {2, 3, 8}}) {
    std::vector<float> x(size_t(n * c * s)), g(x.size());
    for (auto& v : x) v = u(rng);
    for (auto& v : g) v = u(rng);
    std::vector<double> sx(size_t(c), -1), sxx(size_t(c), -1), sg(size_t(c), -1), sgx(size_t(c), -1);
    const int64_t c0 = 1, c1 = c - 1;
    channel_sums(x.data(), n, c, s, c0, c1, sx.data(), sxx.data());
    channel_sums_of_product(g.data(), x.data(), n, c, s, c0, c1, sg.data(), sgx.data());
    EXPECT_EQ(sx[0], -1) << "a channel outside the range was written";
    EXPECT_EQ(sgx[size_t(c - 1)], -1) << "a channel outside the range was written";
    for (int64_t k = c0; k < c1; ++k) {
      double a = 0, b = 0, d = 0, e = 0;
      for (int64_t i = 0; i < n; ++i)
        for (int64_t j = 0; j < s; ++j) {
          const double xv = x[size_t((i * c + k) * s + j)], gv = g[size_t((i * c + k) * s + j)];
          a += xv, b += xv * xv, d += gv, e += gv * xv;
        }
      EXPECT_NEAR(sx[size_t(k)], a, 1e-12 * n * s) << "channel " << k;
      EXPECT_NEAR(sxx[size_t(k)], b, 1e-12 * n * s) << "channel " << k;
      EXPECT_NEAR(sg[size_t(k)], d, 1e-12 * n * s) << "channel " << k;
      EXPECT_NEAR(sgx[size_t(k)], e, 1e-12 * n * s) << "channel " << k;
    }
    std::vector<float> scale(static_cast<size_t>(c)), slope(scale), offset(scale), dx(x.size(), 99);
    for (int64_t k = 0; k < c; ++k) scale[size_t(k)] = float(k + 1), slope[size_t(k)] = 0.5f * float(k), offset[size_t(k)] = -float(k);
    scaled_minus_line(g.data(), x.data(), n, c, s, 0, c, scale.data(), slope.data(), offset.data(), dx.data());
    for (int64_t i = 0; i < n * c * s; ++i) {
      const int64_t k = (i / s) % c;
      EXPECT_FLOAT_EQ(dx[size_t(i)], g[size_t(i)] * scale[size_t(k)] - x[size_t(i)] * slope[size_t(k)] - offset[size_t(k)])
          << "element " << i;
    }
  }
}

// Three ranks (threads here) sum through shared memory for several steps:
// every rank gets the same bits, each element the sum in rank order, and
// the loss terms summed in double.
TEST(SharedMemorySum, EveryRankGetsTheSumInRankOrderStepAfterStep) {
  TempDir d;
  const int ranks = 3;
  const size_t n = 1001;  // not a multiple of the ranks: the parts differ in size
  auto value = [](int rank, int step, size_t i) { return float(std::sin(0.1 * double(i) + rank) * std::pow(10.0, rank - step % 3)); };
  SharedMemorySum first(d.path / "sum", 0, ranks, n, 2, true, 60);
  std::vector<std::vector<std::vector<float>>> got(ranks);
  std::vector<std::vector<double>> terms(ranks);
  auto run = [&](int rank, SharedMemorySum& sum) {
    for (int step = 0; step < 5; ++step) {
      float* slot = sum.slot();
      for (size_t i = 0; i < n; ++i) slot[i] = value(rank, step, i);
      std::vector<double> t{double(rank), 0.5 * rank + step};
      const float* all = sum.sum(t);
      got[rank].emplace_back(all, all + n);
      if (step == 4) terms[rank] = t;
    }
  };
  std::vector<std::unique_ptr<SharedMemorySum>> others;
  for (int r = 1; r < ranks; ++r) others.push_back(std::make_unique<SharedMemorySum>(d.path / "sum", r, ranks, n, 2, false, 60));
  std::vector<std::thread> threads;
  threads.emplace_back(run, 0, std::ref(first));
  for (int r = 1; r < ranks; ++r) threads.emplace_back(run, r, std::ref(*others[size_t(r - 1)]));
  for (auto& t : threads) t.join();
  for (int step = 0; step < 5; ++step)
    for (size_t i = 0; i < n; ++i) {
      const float expected = (value(0, step, i) + value(1, step, i)) + value(2, step, i);
      for (int r = 0; r < ranks; ++r) ASSERT_EQ(got[r][size_t(step)][i], expected) << "rank " << r << " step " << step << " element " << i;
    }
  for (int r = 0; r < ranks; ++r) EXPECT_EQ(terms[r], (std::vector<double>{3.0, 1.5 + 3 * 4}));
}

// A rank whose process is gone (a killed rank) fails the others' sum at
// once, naming it, not at the timeout.
TEST(SharedMemorySum, ARankWhoseProcessIsGoneFailsTheOthersAtOnce) {
  TempDir d;
  SharedMemorySum mine(d.path / "sum", 0, 2, 16, 1, true, 600);
  const pid_t child = fork();
  if (child == 0) {  // joins, then dies before its first sum
    SharedMemorySum joined(d.path / "sum", 1, 2, 16, 1, false, 600);
    _exit(0);
  }
  waitpid(child, nullptr, 0);
  std::vector<double> terms{1};
  const auto t0 = std::chrono::steady_clock::now();
  try {
    mine.sum(terms);
    FAIL() << "the sum returned without rank 1";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rank 1 (pid " + std::to_string(child) + ") is gone"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}
