#include "nodes/stages/learning/torch_state.h"

#include <cmath>
#include <cstring>
#include <dlfcn.h>
#include <fmt/format.h>
#include <mutex>
#include <sstream>

#include "base/io/attempt_folder.h"
#include "nodes/stages/learning/bernoulli_rows.h"
#include "nodes/stages/learning/whole_batch.h"

namespace furrow {

namespace {

constexpr char kMagic[8] = {'F', 'R', 'W', 'T', 'S', 'T', '1', '\n'};

template <class T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <class T>
T get(const std::string& s, size_t& pos) {
  if (pos + sizeof(T) > s.size()) throw std::runtime_error("model state is truncated");
  T v;
  std::memcpy(&v, s.data() + pos, sizeof(T));
  pos += sizeof(T);
  return v;
}

// Parameters, then buffers (batch-norm running statistics), by name.
std::vector<std::pair<std::string, torch::Tensor>> tensors_of(torch::nn::Module& m) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (auto& p : m.named_parameters(true)) out.emplace_back("p:" + p.key(), p.value());
  for (auto& b : m.named_buffers(true)) out.emplace_back("b:" + b.key(), b.value());
  return out;
}

std::mutex training_mutex;
std::mutex construction_mutex;

}  // namespace

std::string save_state(torch::nn::Module& module) {
  std::string s(kMagic, sizeof(kMagic));
  const auto ts = tensors_of(module);
  put<uint32_t>(s, uint32_t(ts.size()));
  for (const auto& [name, t0] : ts) {
    const torch::Tensor t = t0.detach().contiguous();
    put<uint32_t>(s, uint32_t(name.size()));
    s += name;
    const bool is_float = t.scalar_type() == torch::kFloat;
    if (!is_float && t.scalar_type() != torch::kLong) throw std::runtime_error("save_state: unsupported tensor type in " + name);
    put<uint8_t>(s, is_float ? 0 : 1);
    put<uint32_t>(s, uint32_t(t.dim()));
    for (int64_t d : t.sizes()) put<int64_t>(s, d);
    s.append(static_cast<const char*>(t.data_ptr()), size_t(t.numel()) * t.element_size());
  }
  return s;
}

void load_state(torch::nn::Module& module, const std::string& bytes) {
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw std::runtime_error("model state: not a Furrow tensor state");
  size_t pos = sizeof(kMagic);
  const auto ts = tensors_of(module);
  const uint32_t n = get<uint32_t>(bytes, pos);
  if (n != ts.size()) throw std::runtime_error(fmt::format("model state has {} tensors, the network {}", n, ts.size()));
  torch::NoGradGuard no_grad;
  for (const auto& [name, t] : ts) {
    const uint32_t len = get<uint32_t>(bytes, pos);
    if (pos + len > bytes.size()) throw std::runtime_error("model state is truncated");
    const std::string stored = bytes.substr(pos, len);
    pos += len;
    if (stored != name) throw std::runtime_error("model state: expected " + name + ", found " + stored);
    const uint8_t type = get<uint8_t>(bytes, pos);
    const uint32_t dim = get<uint32_t>(bytes, pos);
    std::vector<int64_t> sizes(dim);
    for (auto& d : sizes) d = get<int64_t>(bytes, pos);
    if (sizes != t.sizes().vec() || (type == 0) != (t.scalar_type() == torch::kFloat))
      throw std::runtime_error("model state: " + name + " has another shape or type than the network's");
    const size_t nbytes = size_t(t.numel()) * t.element_size();
    if (pos + nbytes > bytes.size()) throw std::runtime_error("model state is truncated");
    torch::Tensor src = torch::empty(sizes, t.options());
    std::memcpy(src.data_ptr(), bytes.data() + pos, nbytes);
    pos += nbytes;
    t.copy_(src);
  }
  if (pos != bytes.size()) throw std::runtime_error("model state has trailing bytes");
}

std::unique_lock<std::mutex> lock_training() { return std::unique_lock<std::mutex>(training_mutex); }

std::unique_lock<std::mutex> lock_network_construction() { return std::unique_lock<std::mutex>(construction_mutex); }

at::Generator training_generator(uint64_t seed) { return at::detail::createCPUGenerator(seed); }

torch::Tensor SeededDropoutImpl::forward(const torch::Tensor& x) {
  if (!is_training() || p_ <= 0) return x;
  // With ranks the whole batch's masks, this rank's rows (whole_batch.h);
  // alone, the batch's own: bernoulli_'s bits either way (bernoulli_rows.h).
  const WholeBatch* whole = current_whole_batch();
  const auto keep =
      x.scalar_type() == torch::kFloat
          ? bernoulli_rows(generator_, 1 - p_, whole_batch_shape(x.sizes()), whole ? whole->first : 0, x.size(0))
          : this_ranks_rows(torch::empty(whole_batch_shape(x.sizes()), x.options()).bernoulli_(1 - p_, generator_), x.size(0));
  return x * keep / (1 - p_);
}

namespace {
// OpenBLAS (libtorch's BLAS on Debian) runs its own thread pool, as wide as
// the machine, inside each of libtorch's intra-op threads: 2 + 2 threads on
// 2 cores. Measured on the 64² VAE: 1 libtorch thread 240 maps/s, 2 with
// OpenBLAS's default 90-165, 2 with OpenBLAS at one thread 270. Looked up at
// run time so that another BLAS simply leaves this alone.
using BlasThreadsSetter = void (*)(int);
using BlasThreadsGetter = int (*)();
BlasThreadsSetter openblas_setter() {
  static const auto f = reinterpret_cast<BlasThreadsSetter>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  return f;
}
int openblas_threads() {
  static const auto f = reinterpret_cast<BlasThreadsGetter>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  return f ? f() : 0;
}
}  // namespace

namespace {
std::mutex blas_mutex;
int blas_scopes = 0;       // open TorchThreads scopes, all threads
int blas_before_scopes = 0;  // OpenBLAS's count before the first opened (0: no OpenBLAS)
}  // namespace

TorchThreads::TorchThreads(int threads) : previous_(torch::get_num_threads()) {
  torch::set_num_threads(std::max(1, threads));
  std::lock_guard<std::mutex> lock(blas_mutex);
  if (blas_scopes++ == 0) {
    blas_before_scopes = openblas_threads();
    if (auto set = openblas_setter(); set && blas_before_scopes > 0) set(1);
  }
}
TorchThreads::~TorchThreads() {
  torch::set_num_threads(previous_);
  std::lock_guard<std::mutex> lock(blas_mutex);
  if (--blas_scopes == 0)
    if (auto set = openblas_setter(); set && blas_before_scopes > 0) set(blas_before_scopes);
}

namespace {
std::filesystem::path checkpoint_file(const std::filesystem::path& dir, const std::string& name) { return dir / (name + ".ckpt"); }

torch::Tensor bytes_tensor(const std::string& s) {
  auto t = torch::empty({int64_t(s.size())}, torch::kUInt8);
  std::memcpy(t.data_ptr(), s.data(), s.size());
  return t;
}
std::string tensor_bytes(const torch::Tensor& t) {
  return std::string(static_cast<const char*>(t.contiguous().data_ptr()), size_t(t.numel()));
}
}  // namespace

void save_checkpoint(const std::filesystem::path& dir, const std::string& name, torch::nn::Module& model,
                     torch::optim::Optimizer& optimizer, at::Generator& rng, const Checkpoint& c) {
  torch::serialize::OutputArchive ar;
  ar.write("epoch", torch::tensor(int64_t(c.epoch)));
  ar.write("model_state", bytes_tensor(save_state(model)));
  torch::serialize::OutputArchive opt;
  optimizer.save(opt);
  ar.write("optimizer", opt);
  ar.write("torch_rng", rng.get_state());
  std::ostringstream shuffle;
  shuffle << c.shuffle;
  ar.write("shuffle_rng", bytes_tensor(shuffle.str()));
  auto h = torch::zeros({int64_t(c.history.size()), 6}, torch::kDouble);
  for (size_t i = 0; i < c.history.size(); ++i) {
    const auto& e = c.history[i];
    const double row[6] = {double(e.epoch), e.loss, e.recon, e.kl, e.seconds, e.samples_per_second};
    for (int k = 0; k < 6; ++k) h[int64_t(i)][k] = row[k];
  }
  ar.write("history", h);
  std::filesystem::create_directories(dir);
  // This attempt's own partial file: two processes training one key at once
  // (a cache without locks across clients) each write whole checkpoints.
  const auto file = checkpoint_file(dir, name), tmp = dir / (name + ".ckpt.partial." + unique_attempt_name());
  ar.save_to(tmp.string());
  std::filesystem::rename(tmp, file);
}

bool load_checkpoint(const std::filesystem::path& dir, const std::string& name, torch::nn::Module& model,
                     torch::optim::Optimizer& optimizer, at::Generator& rng, Checkpoint& c) {
  const auto file = checkpoint_file(dir, name);
  if (dir.empty() || !std::filesystem::exists(file)) return false;
  torch::serialize::InputArchive ar;
  ar.load_from(file.string());
  // A fresh tensor for every read: the archive hands out its own storage.
  auto read = [&](const char* key) {
    torch::Tensor v;
    ar.read(key, v);
    return v;
  };
  torch::Tensor t = read("epoch");
  c.epoch = int(t.item<int64_t>());
  t = read("model_state");
  load_state(model, tensor_bytes(t));
  torch::serialize::InputArchive opt;
  ar.read("optimizer", opt);
  optimizer.load(opt);
  t = read("torch_rng");
  rng.set_state(t);
  t = read("shuffle_rng");
  std::istringstream shuffle(tensor_bytes(t));
  shuffle >> c.shuffle;
  t = read("history");
  c.history.clear();
  for (int64_t i = 0; i < t.size(0); ++i) {
    EpochStats e;
    e.epoch = int(t[i][0].item<double>());
    e.loss = t[i][1].item<double>(), e.recon = t[i][2].item<double>(), e.kl = t[i][3].item<double>();
    e.seconds = t[i][4].item<double>(), e.samples_per_second = t[i][5].item<double>();
    c.history.push_back(e);
  }
  return true;
}

void check_loss(double loss, double limit, int epoch, int batch, const std::filesystem::path& checkpoint_dir, int kept_epoch) {
  if (std::isfinite(loss) && loss <= limit) return;
  const std::string kept = checkpoint_dir.empty() ? "no checkpoint is kept (none was asked for)"
                           : kept_epoch > 0        ? fmt::format("the checkpoint of epoch {} is kept in {}", kept_epoch, checkpoint_dir.string())
                                                   : "no epoch had finished, so there is no checkpoint";
  throw TrainingError(fmt::format("epoch {}, batch {}: the loss is {} ({}); {}", epoch, batch, loss,
                                  std::isfinite(loss) ? fmt::format("above the limit {}", limit) : "not a number", kept));
}

}  // namespace furrow
