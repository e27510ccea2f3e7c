// One rank of a data-parallel training on the learning tests' fixtures, for
// the DataParallel tests in test_learning.cpp:
//   furrow-test-rank vae|wen RENDEZVOUS RANK RANKS OUT [gloo]
// writes the trained state to OUT and each epoch's loss to OUT.loss; with
// `gloo` the ranks sum through Gloo as on several machines.
#include <fstream>
#include <iostream>
#include <string>

#include "learning_fixtures.h"

namespace {

void write_losses(const std::string& out, const std::vector<furrow::EpochStats>& history) {
  std::ofstream losses(out + ".loss");
  losses.precision(17);
  for (const auto& e : history) losses << e.loss << "\n";
}

furrow::DataParallel parallel(char** argv) {
  furrow::DataParallel p;
  p.rendezvous = argv[2];
  p.rank = std::stoi(argv[3]);
  p.ranks = std::stoi(argv[4]);
  p.shared_memory = !(argv[6] && std::string(argv[6]) == "gloo");
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  if ((argc != 6 && argc != 7) || (std::string(argv[1]) != "vae" && std::string(argv[1]) != "wen")) {
    std::cerr << "usage: furrow-test-rank vae|wen RENDEZVOUS RANK RANKS OUT [gloo]\n";
    return 2;
  }
  const std::string out = argv[5];
  try {
    if (std::string(argv[1]) == "vae") {
      furrow::VaeTrainOptions o = furrow::test::two_rank_vae();
      o.parallel = parallel(argv);
      const furrow::TrainedVae v = furrow::train_vae(furrow::test::stripe_maps(12, 16, 3), o);
      std::ofstream(out, std::ios::binary) << v.state;
      write_losses(out, v.history);
    } else {
      furrow::WenTrainOptions o = furrow::test::two_rank_wen();
      o.parallel = parallel(argv);
      Eigen::MatrixXf x, z;
      furrow::test::linear_wen_data(x, z);
      const furrow::TrainedWen w = furrow::train_wen(x, z, o);
      std::ofstream state(out, std::ios::binary);
      for (const auto& s : w.states) state << s;
      write_losses(out, w.history);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rank " << argv[3] << ": " << e.what() << "\n";
    return 1;
  }
}
