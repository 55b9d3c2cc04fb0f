#include "../../train/src/feature_cache.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../testing/temp_dir.h"
#include "radcam/core/error.h"

namespace radcam::train {
namespace {

namespace fs = std::filesystem;

class FeatureCacheTest : public test::TempDirTest {};

TEST_F(FeatureCacheTest, KeyChangesWithAnyByteAndTheLength) {
  std::vector<unsigned char> bytes(1003, 7);
  const auto key = [](const std::vector<unsigned char>& b) {
    return FeatureKey().Add(b.data(), b.size()).value();
  };
  const std::uint64_t k = key(bytes);
  EXPECT_EQ(key(bytes), k);
  for (std::size_t i : {0, 500, 1001, 1002}) {
    auto changed = bytes;
    changed[i] ^= 1;
    EXPECT_NE(key(changed), k) << "byte " << i;
  }
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_NE(key(longer), k);
}

TEST_F(FeatureCacheTest, KeyOfAModuleFollowsItsWeightsAndBuffers) {
  torch::nn::Sequential a(torch::nn::Linear(4, 3), torch::nn::BatchNorm1d(3));
  const std::uint64_t k = FeatureKey().Add(*a).value();
  EXPECT_EQ(FeatureKey().Add(*a).value(), k);
  {
    torch::NoGradGuard no_grad;
    a->parameters()[0][0][0].add_(1e-6);
  }
  const std::uint64_t moved = FeatureKey().Add(*a).value();
  EXPECT_NE(moved, k);
  a->buffers()[0].add_(1);  // a running mean
  EXPECT_NE(FeatureKey().Add(*a).value(), moved);
}

TEST_F(FeatureCacheTest, FileGivesBackWhatWasWrittenUnderItsKeyOnly) {
  const fs::path file = dir_ / "features.bin";
  const torch::Tensor f = torch::rand({5, 7});
  const torch::Tensor b = torch::rand({3, 2}).to(torch::kBFloat16);
  WriteFeatureFile(file, 42, {f, b});
  EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
  std::string why;
  const auto back = ReadFeatureFile(file, 42, &why);
  ASSERT_EQ(back.size(), 2u) << why;
  EXPECT_TRUE(torch::equal(back[0], f));
  EXPECT_EQ(back[1].scalar_type(), torch::kBFloat16);
  EXPECT_TRUE(torch::equal(back[1], b));
  EXPECT_TRUE(ReadFeatureFile(file, 43, &why).empty());
  EXPECT_EQ(why, file.string() + " holds the features of other weights or frames");
  EXPECT_TRUE(ReadFeatureFile(dir_ / "none.bin", 42, &why).empty());
  EXPECT_EQ(why, "") << "no cache is nothing to report";
  fs::resize_file(file, fs::file_size(file) - 1);
  EXPECT_TRUE(ReadFeatureFile(file, 42, &why).empty());
  EXPECT_NE(why.find("is cut short"), std::string::npos) << why;
  EXPECT_THROW(WriteFeatureFile(dir_ / "no-such-folder" / "f.bin", 1, {f}), Error);
}

}  // namespace
}  // namespace radcam::train
