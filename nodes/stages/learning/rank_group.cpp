#include "nodes/stages/learning/rank_group.h"

#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <functional>
#include <stdexcept>
#include <torch/csrc/distributed/c10d/FileStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <unistd.h>

#include "base/io/this_process.h"

namespace furrow {

struct RankGroup::Impl {
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
  // Ranks that all run on one machine sum through shared memory (made at
  // the first sum, when the gradients' size is known); null otherwise.
  bool one_machine = false;
  std::filesystem::path shared_file;
  std::unique_ptr<SharedMemorySum> shared;
  // The same for sum()'s few numbers (batch norm's per-channel sums): no
  // vector, room for the most channels a layer may have.
  std::unique_ptr<SharedMemorySum> small;
};

namespace {
// Where the ranks of one machine share their gradients: memory (/dev/shm)
// where there is such a folder, else beside the rendezvous.
std::filesystem::path shared_file_for(const std::string& rendezvous) {
  std::error_code ec;
  if (std::filesystem::is_directory("/dev/shm", ec))
    return fmt::format("/dev/shm/furrow-ranks-{:016x}", std::hash<std::string>()(std::filesystem::absolute(rendezvous).string()));
  return rendezvous + ".sum";
}
}  // namespace

RankGroup::RankGroup(const DataParallel& p) : impl_(std::make_unique<Impl>()), rank_(p.rank), ranks_(p.ranks) {
  if (p.ranks < 1 || p.rank < 0 || p.rank >= p.ranks)
    throw std::invalid_argument(fmt::format("rank {} of {}: a rank is 0 .. ranks - 1", p.rank, p.ranks));
  if (p.rendezvous.empty()) throw std::invalid_argument("a data-parallel training needs a rendezvous file every rank can reach");
  auto store = c10::make_intrusive<c10d::FileStore>(p.rendezvous, p.ranks);
  auto options = c10d::ProcessGroupGloo::Options::create(std::chrono::milliseconds(int64_t(p.timeout_seconds) * 1000));
  options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname(p.host));
  options->threads = 1;  // one all-reduce at a time: the batch's
  try {
    impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(store, p.rank, p.ranks, options);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("rank {} of {} could not join the others through {}: {}", p.rank, p.ranks, p.rendezvous, e.what()));
  }
  // Every rank's host through the store: one machine's ranks share memory.
  const std::string mine = host_name();
  store->set(fmt::format("host/{}", p.rank), std::vector<uint8_t>(mine.begin(), mine.end()));
  impl_->one_machine = p.shared_memory;
  for (int r = 0; r < p.ranks; ++r) {
    const std::vector<uint8_t> h = store->get(fmt::format("host/{}", r));
    impl_->one_machine = impl_->one_machine && std::string(h.begin(), h.end()) == mine;
  }
  impl_->shared_file = shared_file_for(p.rendezvous);
  timeout_seconds_ = p.timeout_seconds;
}

std::unique_ptr<SharedMemorySum> RankGroup::open_shared(const std::filesystem::path& file, size_t n, size_t terms) {
  std::error_code ec;
  std::unique_ptr<SharedMemorySum> sum;
  if (rank_ == 0) {
    std::filesystem::remove(file, ec);  // a crashed training's
    sum = std::make_unique<SharedMemorySum>(file, 0, ranks_, n, terms, true, timeout_seconds_);
  }
  impl_->group->barrier()->wait();
  if (rank_ != 0) sum = std::make_unique<SharedMemorySum>(file, rank_, ranks_, n, terms, false, timeout_seconds_);
  impl_->group->barrier()->wait();
  if (rank_ == 0) std::filesystem::remove(file, ec);  // mapped by all: the name is no longer needed
  return sum;
}

RankGroup::~RankGroup() = default;

void RankGroup::sum_gradients(torch::nn::Module& net, double weight, std::vector<double>& terms) {
  torch::NoGradGuard no_grad;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<torch::Tensor> grads;
  int64_t n = int64_t(terms.size());
  for (auto& p : net.parameters())
    if (p.grad().defined()) {
      grads.push_back(p.grad());
      n += p.grad().numel();
    }
  if (impl_->one_machine) {
    if (!impl_->shared) impl_->shared = open_shared(impl_->shared_file, size_t(n) - terms.size(), terms.size());
    float* slot = impl_->shared->slot();
    int64_t at = 0;
    for (auto& g : grads) {
      if (g.scalar_type() != torch::kFloat) throw std::logic_error("a data-parallel gradient that is not float32");
      torch::Tensor dst = torch::from_blob(slot + at, {g.numel()}, torch::kFloat);
      torch::mul_out(dst, g.reshape({-1}), weight);
      at += g.numel();
    }
    for (double& t : terms) t *= weight;
    const float* sum = impl_->shared->sum(terms);
    at = 0;
    for (auto& g : grads) {
      g.copy_(torch::from_blob(const_cast<float*>(sum) + at, g.sizes(), torch::kFloat));
      at += g.numel();
    }
    communication_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return;
  }
  // One buffer: one all-reduce a batch, not one per tensor.
  torch::Tensor flat = torch::empty({n}, torch::kFloat64);
  int64_t at = 0;
  for (auto& g : grads) {
    flat.narrow(0, at, g.numel()).copy_(g.reshape({-1}));
    at += g.numel();
  }
  for (double t : terms) flat[at++] = t;
  flat.mul_(weight);
  std::vector<torch::Tensor> io{flat};
  impl_->group->allreduce(io)->wait();
  at = 0;
  for (auto& g : grads) {
    g.copy_(flat.narrow(0, at, g.numel()).reshape(g.sizes()));
    at += g.numel();
  }
  for (double& t : terms) t = flat[at++].item<double>();
  communication_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double RankGroup::take_communication_seconds() {
  const double s = communication_seconds_;
  communication_seconds_ = 0;
  return s;
}

void RankGroup::sum(std::vector<double>& values) {
  constexpr size_t kMost = 2 * 4096 + 1;  // vae.train's max_channels at most, twice, and a count; more: Gloo
  if (impl_->one_machine && values.size() <= kMost) {
    if (!impl_->small) impl_->small = open_shared(impl_->shared_file.string() + ".small", 0, kMost);
    impl_->small->sum(values);
    return;
  }
  torch::Tensor t = torch::tensor(values, torch::kFloat64);
  std::vector<torch::Tensor> io{t};
  impl_->group->allreduce(io)->wait();
  std::copy(t.data_ptr<double>(), t.data_ptr<double>() + t.numel(), values.begin());
}

std::vector<double> RankGroup::gather(const std::vector<double>& mine) {
  const int64_t k = int64_t(mine.size());
  torch::Tensor all = torch::zeros({k * ranks_}, torch::kFloat64);
  for (int64_t i = 0; i < k; ++i) all[rank_ * k + i] = mine[size_t(i)];
  std::vector<torch::Tensor> io{all};
  impl_->group->allreduce(io)->wait();  // zeros elsewhere: the sum is everyone's
  return std::vector<double>(all.data_ptr<double>(), all.data_ptr<double>() + k * ranks_);
}

void RankGroup::broadcast(torch::nn::Module& net) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> all;
  for (auto& p : net.parameters()) all.push_back(p);
  for (auto& b : net.buffers()) all.push_back(b);
  for (auto& t : all) {
    std::vector<torch::Tensor> io{t.contiguous()};
    impl_->group->broadcast(io)->wait();
    t.copy_(io[0]);
  }
}

}  // namespace furrow
