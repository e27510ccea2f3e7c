// One rank of a data-parallel VAE training on the learning tests' stripe
// maps, for Vae.TwoRanksTrainTheModelOneProcessTrainsOnTheSameBatches:
//   furrow-test-vae-rank RENDEZVOUS RANK RANKS OUT
// writes the trained state to OUT and each epoch's loss to OUT.loss.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "learning_fixtures.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: furrow-test-vae-rank RENDEZVOUS RANK RANKS OUT\n";
    return 2;
  }
  try {
    furrow::VaeTrainOptions o = furrow::test::two_rank_vae();
    o.parallel.rendezvous = argv[1];
    o.parallel.rank = std::stoi(argv[2]);
    o.parallel.ranks = std::stoi(argv[3]);
    const furrow::TrainedVae v = furrow::train_vae(furrow::test::stripe_maps(12, 16, 3), o);
    std::ofstream(std::string(argv[4]), std::ios::binary) << v.state;
    std::ofstream losses(std::string(argv[4]) + ".loss");
    losses.precision(17);
    for (const auto& e : v.history) losses << e.loss << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rank " << argv[2] << ": " << e.what() << "\n";
    return 1;
  }
}
