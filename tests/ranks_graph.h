#pragma once
// The small training graph of the ranks tests (tests/test_ranks.cpp and the
// local Slurm cluster's, tests/test_slurm.cpp): --set ranks=N.
#include <fmt/format.h>
#include <string>

namespace furrow::test {

// 24 noise maps of 16² and a small VAE trained on them: an epoch takes
// tens of milliseconds.
inline std::string ranks_graph(int vae_epochs) {
  return fmt::format(R"(vars:
  ranks: 1
nodes:
  times: {{type: seq.range, params: {{count: 24, start: 0, step: 0.25, fps: 10}}}}
  maps: {{type: map.noise, foreach: z, in: {{z: times.values}}, params: {{size: 16, feature_size: 6, octaves: 2, seed: 3}}}}
  vae:
    type: vae.train
    in: {{maps: maps.map}}
    params: {{epochs: {}, batch: 8, latent: 4, base_channels: 4, max_channels: 8, seed: 5, ranks: "${{ranks}}"}}
outputs:
  model: vae.model
  metrics: vae.metrics
)",
                     vae_epochs);
}

}  // namespace furrow::test
