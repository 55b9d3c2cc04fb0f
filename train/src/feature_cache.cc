#include "feature_cache.h"

#include <cstring>
#include <fstream>
#include <system_error>

#include "radcam/core/error.h"

namespace radcam::train {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'R', 'C', 'F', 'E', 'A', 'T', '0', '1'};

std::uint64_t Mix(std::uint64_t h, std::uint64_t word) {
  h ^= word * 0xff51afd7ed558ccdULL;
  h = (h << 31) | (h >> 33);
  return h * 0xc4ceb9fe1a85ec53ULL;
}

void Put(std::ofstream& out, std::int64_t v) { out.write(reinterpret_cast<const char*>(&v), 8); }

bool Get(std::ifstream& in, std::int64_t* v) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(v), 8));
}

}  // namespace

FeatureKey& FeatureKey::Add(const void* bytes, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(bytes);
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h_ = Mix(h_, w);
  }
  std::uint64_t tail = 0;
  if (n > i) std::memcpy(&tail, p + i, n - i);  // never from null (an empty tensor's data)
  h_ = Mix(Mix(h_, tail), n);                   // the length, so that trailing zeros count
  return *this;
}

FeatureKey& FeatureKey::Add(const torch::nn::Module& module) {
  auto add = [this](const torch::Tensor& t) {
    const torch::Tensor c = t.detach().to(torch::kCPU).contiguous();
    Add(static_cast<std::uint64_t>(c.scalar_type()));
    for (const auto s : c.sizes()) Add(static_cast<std::uint64_t>(s));
    Add(c.data_ptr(), c.nbytes());
  };
  for (const auto& p : module.named_parameters()) add(p.value());
  for (const auto& b : module.named_buffers()) add(b.value());
  return *this;
}

void WriteFeatureFile(const fs::path& file, std::uint64_t key,
                      const std::vector<torch::Tensor>& tensors) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(kMagic, sizeof kMagic);
    Put(out, static_cast<std::int64_t>(key));
    Put(out, static_cast<std::int64_t>(tensors.size()));
    for (const auto& t : tensors) {
      Put(out, static_cast<std::int64_t>(t.scalar_type()));
      Put(out, t.dim());
      for (const auto s : t.sizes()) Put(out, s);
    }
    for (const auto& t : tensors) {
      const torch::Tensor c = t.contiguous();
      out.write(static_cast<const char*>(c.data_ptr()), static_cast<std::streamsize>(c.nbytes()));
    }
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw Error(file.string() + ": cannot write (disk full?)");
    }
  }
  fs::rename(tmp, file);
}

std::vector<torch::Tensor> ReadFeatureFile(const fs::path& file, std::uint64_t key,
                                           std::string* why) {
  why->clear();
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec) return {};  // no cache: nothing to say
  std::ifstream in(file, std::ios::binary);
  char magic[sizeof kMagic];
  std::int64_t stored_key = 0, count = 0;
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0 ||
      !Get(in, &stored_key) || !Get(in, &count) || count < 0 || count > 16) {
    *why = file.string() + " is not a feature cache";
    return {};
  }
  if (static_cast<std::uint64_t>(stored_key) != key) {
    *why = file.string() + " holds the features of other weights or frames";
    return {};
  }
  std::vector<torch::Tensor> out;
  std::uint64_t bytes = 0;
  for (std::int64_t i = 0; i < count; ++i) {
    std::int64_t type = 0, dim = 0;
    if (!Get(in, &type) || !Get(in, &dim) || dim < 0 || dim > 8 || type < 0 ||
        type >= static_cast<std::int64_t>(torch::ScalarType::NumOptions)) {
      *why = file.string() + ": its header is cut short or corrupt";
      return {};
    }
    std::vector<std::int64_t> sizes(static_cast<std::size_t>(dim));
    for (auto& s : sizes) {
      if (!Get(in, &s) || s < 0) {
        *why = file.string() + ": its header is cut short or corrupt";
        return {};
      }
    }
    out.push_back(
        torch::empty(sizes, torch::TensorOptions().dtype(static_cast<torch::ScalarType>(type))));
    bytes += out.back().nbytes();
  }
  if (static_cast<std::uint64_t>(in.tellg()) + bytes != size) {
    *why = file.string() + " is cut short (" + std::to_string(size) + " bytes, " +
           std::to_string(static_cast<std::uint64_t>(in.tellg()) + bytes) + " expected)";
    return {};
  }
  for (auto& t : out) {
    if (!in.read(static_cast<char*>(t.data_ptr()), static_cast<std::streamsize>(t.nbytes()))) {
      *why = file.string() + ": cannot read";
      return {};
    }
  }
  return out;
}

}  // namespace radcam::train
