#pragma once
// Training in several processes at once, data-parallel (plain types, no
// libtorch): each rank takes its share of every batch, the ranks' gradients
// are summed by an all-reduce (libtorch's c10d over Gloo), and every rank
// steps the same optimizer with the same sum, so all keep the same weights.
//
//   VaeTrainOptions o;                                // the same on every rank
//   o.parallel = {2, rank, "/shared/run/vae.store"};  // rank 0 and rank 1
//   TrainedVae vae = train_vae(maps, o);              // identical on both
#include <string>
#include <utility>

namespace furrow {

struct DataParallel {
  int ranks = 1;           // processes training together (1: this one alone)
  int rank = 0;            // this process's, 0 .. ranks - 1
  // A file every rank can reach (the run's work folder on a shared
  // filesystem): the rendezvous, c10d's FileStore. A new file for each
  // training; it must not exist when the first rank starts.
  std::string rendezvous;
  std::string host = "127.0.0.1";  // the address this rank's Gloo device listens on
  int timeout_seconds = 600;       // a rank that does not answer this long fails the others
  // Ranks that find themselves on one machine sum through shared memory;
  // false makes them sum through Gloo as ranks on several machines do (the
  // tests' way to run that path on one machine).
  bool shared_memory = true;
};

// The first and one-past-last sample of `rank`'s share of a batch of
// `batch` samples: contiguous, the sizes differing by at most one.
inline std::pair<long, long> rank_share(long batch, int rank, int ranks) {
  return {batch * rank / ranks, batch * (rank + 1) / ranks};
}

}  // namespace furrow
