#include "nodes/stages/learning/rank_group.h"

#include <fmt/format.h>
#include <torch/csrc/distributed/c10d/FileStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>

#include <chrono>
#include <stdexcept>

namespace furrow {

struct RankGroup::Impl {
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
};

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

void RankGroup::broadcast(at::Generator& rng) {
  std::vector<torch::Tensor> io{rng.get_state().contiguous()};
  impl_->group->broadcast(io)->wait();
  rng.set_state(io[0]);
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

void RankGroup::average_buffers(torch::nn::Module& net) {
  torch::NoGradGuard no_grad;
  for (auto& b : net.buffers()) {
    if (!b.is_floating_point()) continue;  // counters: the same on every rank
    std::vector<torch::Tensor> io{b.contiguous()};
    impl_->group->allreduce(io)->wait();
    b.copy_(io[0].div_(double(ranks_)));
  }
}

}  // namespace furrow
