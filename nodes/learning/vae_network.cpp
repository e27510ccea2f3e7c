#include "nodes/learning/vae_network.h"

namespace furrow {

namespace nn = torch::nn;

namespace {
// BN, LeakyReLU(0.2), dropout: what follows every layer but the last (Fig. 3).
void add_post(nn::Sequential& s, int channels, double dropout, const at::Generator& rng) {
  s->push_back(nn::BatchNorm2d(channels));
  s->push_back(nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2)));
  if (dropout > 0) s->push_back(SeededDropout(dropout, rng));
}
}  // namespace

VaeNetImpl::VaeNetImpl(const VaeArchitecture& a, at::Generator rng) : arch_(a), rng_(std::move(rng)) {
  check_architecture(a);
  const int depth = a.depth();
  encoder_ = nn::Sequential();
  int in = 1;
  for (int l = 0; l < depth; ++l) {
    const int out = a.channels(l);
    // kernel 5, stride 2, padding 2: exactly halves an even size
    encoder_->push_back(nn::Conv2d(nn::Conv2dOptions(in, out, 5).stride(2).padding(2)));
    add_post(encoder_, out, a.dropout, rng_);
    in = out;
  }
  bottleneck_channels_ = in;
  const int flat = in * 4 * 4;
  to_mu_ = nn::Linear(flat, a.latent);
  to_logvar_ = nn::Linear(flat, a.latent);
  from_latent_ = nn::Linear(a.latent, flat);

  decoder_ = nn::Sequential();
  add_post(decoder_, in, a.dropout, rng_);  // after from_latent_
  for (int l = depth - 1; l >= 0; --l) {
    const int out = l == 0 ? 1 : a.channels(l - 1);
    if (a.decoder == "transpose") {
      // output_padding 1 makes the transposed convolution exactly double the size
      decoder_->push_back(nn::ConvTranspose2d(nn::ConvTranspose2dOptions(in, out, 5).stride(2).padding(2).output_padding(1)));
    } else {
      decoder_->push_back(nn::Upsample(nn::UpsampleOptions().scale_factor(std::vector<double>{2, 2}).mode(torch::kNearest)));
      decoder_->push_back(nn::Conv2d(nn::Conv2dOptions(in, out, 5).stride(1).padding(2)));
    }
    if (l == 0) decoder_->push_back(nn::Tanh());
    else add_post(decoder_, out, a.dropout, rng_);
    in = out;
  }
  register_module("encoder", encoder_);
  register_module("to_mu", to_mu_);
  register_module("to_logvar", to_logvar_);
  register_module("from_latent", from_latent_);
  register_module("decoder", decoder_);
}

std::pair<torch::Tensor, torch::Tensor> VaeNetImpl::encode(const torch::Tensor& x) {
  const auto h = encoder_->forward(x).flatten(1);
  // Clamped so that exp(logvar) stays finite when nothing else bounds it
  // (a KL weight of 0); inside the range the gradient is untouched.
  return {to_mu_->forward(h), to_logvar_->forward(h).clamp(-30, 20)};
}

torch::Tensor VaeNetImpl::decode(const torch::Tensor& z) {
  const auto h = from_latent_->forward(z).view({z.size(0), bottleneck_channels_, 4, 4});
  return decoder_->forward(h);
}

VaeOutput VaeNetImpl::forward(const torch::Tensor& x) {
  auto [mu, logvar] = encode(x);
  torch::Tensor z = mu;
  if (is_training()) z = mu + torch::exp(0.5 * logvar) * torch::randn(mu.sizes(), rng_, mu.options());
  return {decode(z), mu, logvar};
}

}  // namespace furrow
