#pragma once
// The VAE's architecture (paper section 5.1, Fig. 3), plain data so that
// graph code can describe a network without including libtorch.
#include <string>

namespace furrow {

struct VaeArchitecture {
  int size = 256;           // input and output maps are size × size, a power of two in 64..1024
  int latent = 128;         // latent dimension (the paper: 128)
  int base_channels = 16;   // channels after the first convolution; doubling per layer...
  int max_channels = 256;   // ...up to this
  double dropout = 0;       // the paper keeps 0.8 (dropout 0.2: graphs/paper.yaml); see lib/learn.yaml for why 0
  // "transpose": ConvTranspose2d(k5, s2) upsampling, as the paper's
  // deconvolutions; "resize": nearest-neighbour ×2 then Conv2d(k5, s1), the
  // same receptive field without the transposed convolution.
  std::string decoder = "transpose";
  // A linear path beside the convolutions: the latent mean is a linear
  // projection of the whole map (the encoder's convolutions give the
  // log-variance), and the decoder's output is the convolutions' plus a
  // linear map of the latent (no tanh). Training starts
  // it at the maps' principal components, the convolutions silent; they
  // learn what the linear code leaves over. Not in the paper; see
  // vae.train's `linear_path` for why (the paper's network alone: false).
  bool linear_path = true;

  // Strided layers from size down to the 4 × 4 bottleneck.
  int depth() const;
  int channels(int layer) const;  // output channels of encoder layer `layer` (0-based)
};

// Throws std::invalid_argument naming the problem (size not a power of two...).
void check_architecture(const VaeArchitecture& a);

}  // namespace furrow
