// vae_encode / vae_decode: the trained VAE in inference mode (batch norm
// with its running statistics, no dropout, z = mu), on one libtorch thread
// (see TorchThreads: the same numbers whatever ran before).
#include <fmt/format.h>

#include "nodes/stages/learning/map_tensors.h"
#include "nodes/stages/learning/torch_state.h"
#include "nodes/stages/learning/vae_network.h"
#include "nodes/stages/learning/vae_training.h"

namespace furrow {

namespace {
constexpr int64_t kChunk = 16;  // maps per forward pass: bounds memory at 1024²

VaeNet restore(const TrainedVae& vae) {
  VaeNet net{nullptr};
  {
    auto building = lock_network_construction();  // initial weights are drawn, then overwritten
    net = VaeNet(vae.arch);
  }
  load_state(*net, vae.state);
  net->eval();
  return net;
}
}  // namespace

Eigen::MatrixXf vae_encode(const TrainedVae& vae, const MapSource& maps, Eigen::MatrixXf* logvar) {
  if (maps.size() != vae.arch.size)
    throw std::invalid_argument(fmt::format("the maps are {0}×{0}, the VAE takes {1}×{1}", maps.size(), vae.arch.size));
  torch::NoGradGuard no_grad;
  TorchThreads threads(1);
  VaeNet net = restore(vae);
  const int64_t n = int64_t(maps.count()), k = vae.arch.latent;
  Eigen::MatrixXf mu(n, k);
  if (logvar) logvar->resize(n, k);
  for (int64_t lo = 0; lo < n; lo += kChunk) {
    const int64_t hi = std::min(n, lo + kChunk);
    const MapSet chunk = read_maps(maps, size_t(lo), size_t(hi - lo));
    auto [m, lv] = net->encode(maps_tensor(chunk, vae.encoding) * masks_tensor(chunk));
    const auto ma = m.accessor<float, 2>(), la = lv.accessor<float, 2>();
    for (int64_t i = lo; i < hi; ++i)
      for (int64_t j = 0; j < k; ++j) {
        mu(i, j) = ma[i - lo][j];
        if (logvar) (*logvar)(i, j) = la[i - lo][j];
      }
  }
  return mu;
}

Eigen::MatrixXf vae_encode(const TrainedVae& vae, const MapSet& maps, Eigen::MatrixXf* logvar) {
  return vae_encode(vae, MapSetSource(maps), logvar);
}

struct LoadedVae::Impl {
  VaeArchitecture arch;
  MapEncoding encoding;
  VaeNet net{nullptr};
};

LoadedVae::LoadedVae(const TrainedVae& vae) : impl_(std::make_unique<Impl>()) {
  impl_->arch = vae.arch, impl_->encoding = vae.encoding;
  impl_->net = restore(vae);
}

LoadedVae::~LoadedVae() = default;

int LoadedVae::size() const { return impl_->arch.size; }

std::vector<float> LoadedVae::decode(const Eigen::MatrixXf& latents) const {
  const VaeArchitecture& arch = impl_->arch;
  if (latents.cols() != arch.latent)
    throw std::invalid_argument(fmt::format("latent vectors have {} values, the VAE {}", latents.cols(), arch.latent));
  torch::NoGradGuard no_grad;
  TorchThreads threads(1);
  const int64_t n = latents.rows(), k = latents.cols(), texels = int64_t(arch.size) * arch.size;
  // Eigen is column-major; the tensor wants rows.
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = latents;
  const torch::Tensor z = torch::from_blob(const_cast<float*>(rows.data()), {n, k}, torch::kFloat).clone();
  std::vector<float> out(size_t(n * texels));
  for (int64_t lo = 0; lo < n; lo += kChunk) {
    const int64_t hi = std::min(n, lo + kChunk);
    const torch::Tensor y = decode_maps(impl_->net->decode(z.slice(0, lo, hi)), impl_->encoding).contiguous();
    std::memcpy(out.data() + lo * texels, y.data_ptr<float>(), size_t((hi - lo) * texels) * sizeof(float));
  }
  return out;
}

std::vector<float> vae_decode(const TrainedVae& vae, const Eigen::MatrixXf& latents) {
  if (latents.cols() != vae.arch.latent)
    throw std::invalid_argument(fmt::format("latent vectors have {} values, the VAE {}", latents.cols(), vae.arch.latent));
  return LoadedVae(vae).decode(latents);
}

}  // namespace furrow
