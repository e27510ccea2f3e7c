#include "nodes/stages/learning/vae_network.h"

#include "nodes/stages/learning/adjoint_transposed_conv.h"
#include "nodes/stages/learning/shared_batch_norm.h"
#include "nodes/stages/learning/vae_training.h"
#include "nodes/stages/learning/whole_batch.h"

namespace furrow {

namespace nn = torch::nn;

namespace {
// BN, LeakyReLU(0.2), dropout: what follows every layer but the last (Fig. 3).
void add_post(nn::Sequential& s, int channels, double dropout, const at::Generator& rng) {
  s->push_back(SharedBatchNorm(channels));  // nn::BatchNorm2d alone; the whole batch's with ranks
  s->push_back(nn::LeakyReLU(nn::LeakyReLUOptions().negative_slope(0.2).inplace(true)));  // on batch norm's fresh output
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
      // output_padding 1 makes the transposed convolution exactly double the
      // size; computed by its adjoint, twice as fast (adjoint_transposed_conv.h)
      decoder_->push_back(AdjointConvTranspose2d(nn::ConvTranspose2dOptions(in, out, 5).stride(2).padding(2).output_padding(1)));
    } else {
      decoder_->push_back(nn::Upsample(nn::UpsampleOptions().scale_factor(std::vector<double>{2, 2}).mode(torch::kNearest)));
      decoder_->push_back(nn::Conv2d(nn::Conv2dOptions(in, out, 5).stride(1).padding(2)));
    }
    if (l == 0) {
      if (!a.linear_path) decoder_->push_back(nn::Tanh());  // the linear path's sum is unbounded, as PCA's
    } else {
      add_post(decoder_, out, a.dropout, rng_);
    }
    in = out;
  }
  register_module("encoder", encoder_);
  register_module("to_mu", to_mu_);
  register_module("to_logvar", to_logvar_);
  register_module("from_latent", from_latent_);
  register_module("decoder", decoder_);
  if (a.linear_path) {
    const int64_t texels = int64_t(a.size) * a.size;
    linear_encoder_ = register_module("linear_encoder", nn::Linear(texels, a.latent));
    linear_decoder_ = register_module("linear_decoder", nn::Linear(a.latent, texels));
    // Zero until start_linear_path (train_vae calls it before the first
    // epoch). to_mu_ stays constructed but unused on this path, so that the
    // other layers' initial draws are the same with and without it.
    torch::NoGradGuard no_grad;
    for (auto* l : {&linear_encoder_, &linear_decoder_}) (*l)->weight.zero_(), (*l)->bias.zero_();
  }
}

std::vector<torch::Tensor> VaeNetImpl::linear_path_parameters() const {
  if (!arch_.linear_path) return {};
  return {linear_encoder_->weight, linear_encoder_->bias, linear_decoder_->weight, linear_decoder_->bias};
}

std::vector<torch::Tensor> VaeNetImpl::convolutional_parameters() const {
  const auto linear = linear_path_parameters();
  std::vector<torch::Tensor> rest;
  for (const auto& p : parameters()) {
    bool in_linear = false;
    for (const auto& l : linear) in_linear = in_linear || l.is_same(p);
    if (!in_linear) rest.push_back(p);
  }
  return rest;
}

void VaeNetImpl::start_linear_path(const PrincipalComponents& pc) {
  if (!arch_.linear_path) throw std::logic_error("start_linear_path: the VAE has no linear path");
  const int64_t texels = int64_t(arch_.size) * arch_.size, k = std::min<int64_t>(arch_.latent, pc.sd.size());
  if (pc.mean.size() != texels) throw std::invalid_argument("start_linear_path: components of another map size");
  torch::NoGradGuard no_grad;
  // Codes z_i = u_i·(x − m)/σ_1, decoded as m + σ_1 Σ z_i u_i: one scale for
  // every direction (the first has unit variance), so that a distance in the
  // latent is a distance between maps and the WEN's Eq. 10 weighs each
  // direction by what it does to the map. Whitened codes (each direction at
  // unit variance, as the prior would have them) made the WEN spend as much
  // on the faintest direction as on the furrows.
  auto enc_w = linear_encoder_->weight.accessor<float, 2>();  // latent × texels
  auto enc_b = linear_encoder_->bias.accessor<float, 1>();
  auto dec_w = linear_decoder_->weight.accessor<float, 2>();  // texels × latent
  auto dec_b = linear_decoder_->bias.accessor<float, 1>();
  for (int64_t t = 0; t < texels; ++t) dec_b[t] = pc.mean[t];
  const float sd = k > 0 ? std::max(pc.sd[0], 1e-12f) : 1.f;
  for (int64_t i = 0; i < k; ++i) {
    double um = 0;
    for (int64_t t = 0; t < texels; ++t) {
      const float u = pc.directions(t, i);
      enc_w[i][t] = u / sd, dec_w[t][i] = u * sd;
      um += double(u) * pc.mean[t];
    }
    enc_b[i] = float(-um / sd);
  }
  // The decoder's convolutions start silent (their last layer at zero) and
  // learn what the linear code leaves over; the posterior starts narrow
  // (σ = e^-3), or sampling would bury the code in unit-variance noise.
  to_logvar_->bias.fill_(-6);
  for (auto& m : decoder_->modules(false)) {
    if (auto* c = m->as<nn::ConvTranspose2d>(); c && c->options.out_channels() == 1) c->weight.zero_(), c->bias.zero_();
    if (auto* c = m->as<nn::Conv2d>(); c && c->options.out_channels() == 1) c->weight.zero_(), c->bias.zero_();
  }
}

std::pair<torch::Tensor, torch::Tensor> VaeNetImpl::encode(const torch::Tensor& x) {
  const auto h = encoder_->forward(x).flatten(1);
  // With the linear path the code is the principal components' alone (the
  // convolutions set the posterior's spread): the WEN then regresses a
  // well-defined function of the map. Measured on the demo's data, adding
  // the convolutions' mean changed the VAE's kept depth by 0.006 and left
  // the WEN a target it fitted worse.
  const auto mu = arch_.linear_path ? linear_encoder_->forward(x.flatten(1)) : to_mu_->forward(h);
  // Clamped so that exp(logvar) stays finite when nothing else bounds it
  // (a KL weight of 0); inside the range the gradient is untouched.
  return {mu, to_logvar_->forward(h).clamp(-30, 20)};
}

torch::Tensor VaeNetImpl::decode(const torch::Tensor& z) {
  const auto h = from_latent_->forward(z).view({z.size(0), bottleneck_channels_, 4, 4});
  if (!arch_.linear_path) return decoder_->forward(h);
  const auto linear = linear_decoder_->forward(z).view({z.size(0), 1, arch_.size, arch_.size});
  return decoder_->forward(h) + linear;
}

VaeOutput VaeNetImpl::forward(const torch::Tensor& x) {
  auto [mu, logvar] = encode(x);
  torch::Tensor z = mu;
  // With ranks the noise is drawn for the whole batch and this rank's rows
  // taken (WholeBatchScope): one process's draws. Alone: the batch's own.
  if (is_training())
    z = mu + torch::exp(0.5 * logvar) * this_ranks_rows(torch::randn(whole_batch_shape(mu.sizes()), rng_, mu.options()), mu.size(0));
  return {decode(z), mu, logvar};
}

int64_t vae_parameter_count(const VaeArchitecture& a) {
  int64_t n = 0;
  for (const auto& p : VaeNet(a)->parameters()) n += p.numel();
  return n;
}

}  // namespace furrow
