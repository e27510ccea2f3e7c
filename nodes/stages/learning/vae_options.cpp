#include "nodes/stages/learning/vae_options.h"

#include <stdexcept>

namespace furrow {

int VaeArchitecture::depth() const {
  int d = 0;
  for (int s = size; s > 4; s /= 2) ++d;
  return d;
}

int VaeArchitecture::channels(int layer) const {
  int c = base_channels;
  for (int i = 0; i < layer && c < max_channels; ++i) c *= 2;
  return c < max_channels ? c : max_channels;
}

void check_architecture(const VaeArchitecture& a) {
  if (a.size < 8 || (a.size & (a.size - 1)) != 0)
    throw std::invalid_argument("VAE map size " + std::to_string(a.size) + " is not a power of two of at least 8");
  if (a.latent < 1) throw std::invalid_argument("VAE latent size must be positive");
  if (a.base_channels < 1 || a.max_channels < a.base_channels) throw std::invalid_argument("VAE channels: 1 <= base <= max");
  if (a.dropout < 0 || a.dropout >= 1) throw std::invalid_argument("VAE dropout must be in [0, 1)");
  if (a.decoder != "transpose" && a.decoder != "resize")
    throw std::invalid_argument("VAE decoder '" + a.decoder + "' is neither 'transpose' nor 'resize'");
}

}  // namespace furrow
