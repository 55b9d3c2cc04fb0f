#include "radcam/train/network.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "radcam/core/error.h"

namespace radcam::train {
namespace {

GTEST_TEST(CalibNet, OutputShapeAndParameterCount) {
  torch::set_num_threads(1);
  CalibNet net;
  net->eval();
  const torch::Tensor q =
      net->forward(torch::zeros({2, 3, 150, 240}), torch::zeros({2, 1, 150, 240}));
  EXPECT_EQ(q.sizes(), (std::vector<int64_t>{2, 4}));
  EXPECT_EQ(net->backbone->forward(torch::zeros({1, 3, 150, 240})).sizes(),
            (std::vector<int64_t>{1, 128, 37, 60}));  // stride 4 with TF "same" padding

  // By hand. MobileNet to conv_dw_3_relu (no conv biases; batch norm gamma and beta):
  const int64_t mobilenet = (3 * 3 * 3 * 32 + 2 * 32) + (3 * 3 * 32 + 2 * 32) + (32 * 64 + 2 * 64) +
                            (3 * 3 * 64 + 2 * 64) + (64 * 128 + 2 * 128) + (3 * 3 * 128 + 2 * 128);
  EXPECT_EQ(mobilenet, 14016);
  // MlpConv blocks: a 5x5 and two 1x1 convolutions with biases, a PReLU slope per map.
  const int64_t mlp1 = (5 * 5 * 128 * 16 + 16 + 16) + 2 * (16 * 16 + 16 + 16);
  const int64_t mlp2 = (5 * 5 * 16 * 16 + 16 + 16) + 2 * (16 * 16 + 16 + 16);
  // Embeddings of 16 x 37 x 60 features and of the 75 x 120 pooled radar, then the head.
  const int64_t rgb_fc = 16 * 37 * 60 * 50 + 50 + 50;
  const int64_t radar_fc = 75 * 120 * 50 + 50 + 50;
  const int64_t head = (100 * 512 + 512 + 512) + (512 * 256 + 256 + 256) + (256 * 4 + 4);
  EXPECT_EQ(ParameterCount(*net), mobilenet + mlp1 + mlp2 + rgb_fc + radar_fc + head);
  EXPECT_EQ(ParameterCount(*net), 2'483'868);
}

// The depthwise layer is Conv2d(C, C, 3, groups = C): the same outputs and gradients.
GTEST_TEST(DepthwiseConv3x3, EqualsGroupedConvolution) {
  torch::manual_seed(3);
  for (const int stride : {1, 2}) {
    const int padding = stride == 1 ? 1 : 0;
    DepthwiseConv3x3 fast(8, stride, padding);
    torch::nn::Conv2d reference(
        torch::nn::Conv2dOptions(8, 8, 3).stride(stride).padding(padding).groups(8).bias(false));
    {
      torch::NoGradGuard no_grad;
      reference->weight.copy_(fast->weight);
    }
    const torch::Tensor x = torch::randn({2, 8, 11, 14}, torch::requires_grad());
    const torch::Tensor x2 = x.detach().clone().requires_grad_(true);
    const torch::Tensor a = fast->forward(x), b = reference->forward(x2);
    ASSERT_EQ(a.sizes(), b.sizes());
    EXPECT_LT((a - b).abs().max().item<double>(), 1e-5);
    const torch::Tensor upstream = torch::randn(a.sizes());
    (a * upstream).sum().backward();
    (b * upstream).sum().backward();
    EXPECT_LT((x.grad() - x2.grad()).abs().max().item<double>(), 1e-5) << "stride " << stride;
    EXPECT_LT((fast->weight.grad() - reference->weight.grad()).abs().max().item<double>(), 1e-4)
        << "stride " << stride;
  }
}

GTEST_TEST(CalibNet, OverfitsAHandfulOfSamples) {
  torch::set_num_threads(1);
  torch::manual_seed(1);
  NetworkOptions o;
  o.width_px = 64;
  o.height_px = 40;
  o.dropout = 0;
  CalibNet net(o);
  net->Initialise(3);
  const torch::Tensor rgb = torch::randn({4, 3, 40, 64});
  torch::Tensor radar = torch::zeros({4, 1, 40, 64});
  radar.index_put_({torch::indexing::Slice(), 0, torch::indexing::Slice(10, 20), 30}, 0.02);
  const torch::Tensor q =
      torch::nn::functional::normalize(torch::tensor({{1.0, 0.05, -0.02, 0.01},
                                                      {1.0, -0.04, 0.06, 0.0},
                                                      {1.0, 0.0, 0.0, 0.03},
                                                      {1.0, 0.03, 0.03, -0.02}}),
                                       torch::nn::functional::NormalizeFuncOptions().dim(1));
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-3));
  net->train();
  double first = 0, last = 0;
  for (int step = 0; step < 400; ++step) {
    adam.zero_grad();
    const torch::Tensor loss = EuclideanLoss(net->forward(rgb, radar), q);
    loss.backward();
    adam.step();
    if (step == 0) first = loss.item<double>();
    last = loss.item<double>();
  }
  EXPECT_GT(first, 0.1);
  EXPECT_LT(last, 0.03) << "loss went from " << first << " to " << last;
}

GTEST_TEST(CalibNet, SaveAndLoadGiveIdenticalOutputs) {
  torch::set_num_threads(1);
  CalibNet a;
  a->Initialise(5);
  a->eval();
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("radcam_net_" + std::to_string(::getpid()) + ".pt"))
                               .string();
  torch::save(a, path);
  CalibNet b;
  torch::load(b, path);
  b->eval();
  const torch::Tensor rgb = torch::randn({2, 3, 150, 240}), radar = torch::rand({2, 1, 150, 240});
  EXPECT_TRUE(torch::equal(a->forward(rgb, radar), b->forward(rgb, radar)));
  // The backbone alone round-trips too; a wrong file is a clear error.
  SaveBackbone(a, path);
  CalibNet c;
  LoadBackbone(c, path);
  c->eval();
  EXPECT_TRUE(torch::equal(a->backbone->forward(rgb), c->backbone->forward(rgb)));
  { std::ofstream(path) << "not a checkpoint"; }
  EXPECT_THROW(LoadBackbone(c, path), Error);
  std::filesystem::remove(path);
}

// A weight file whose pickle or zip directory states more bytes than the file holds is refused,
// naming the record and the value, before libtorch reserves them (fuzz finding F7: a 1.6 kB file
// made it allocate 1.9 GB).
GTEST_TEST(CalibNet, WeightFileStatingMoreBytesThanItHoldsIsRefused) {
  torch::set_num_threads(1);
  CalibNet net;
  net->Initialise(5);
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("radcam_f7_" + std::to_string(::getpid()) + ".f16.pt"))
                               .string();
  SaveHalfPrecision(net, path);
  EXPECT_NO_THROW(LoadHalfPrecision(net, path));
  std::string good;
  {
    std::ifstream in(path, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto load_with = [&](const std::string& bytes) {
    { std::ofstream(path, std::ios::binary) << bytes; }
    try {
      LoadHalfPrecision(net, path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  // The first tensor name in data.pkl is a BINUNICODE opcode ('X', a 4-byte length, the name).
  const std::size_t name = good.find("backbone/");
  ASSERT_NE(name, std::string::npos);
  ASSERT_EQ(good[name - 5], 'X');
  std::string bad = good;
  bad.replace(name - 4, 4, std::string("\x00\x00\x00\x71", 4));
  const std::string pickle = load_with(bad);
  EXPECT_NE(pickle.find(path + ": corrupt or not a radcam checkpoint (record '"), std::string::npos)
      << pickle;
  EXPECT_NE(pickle.find("data.pkl': the pickle opcode 0x58 at byte "), std::string::npos) << pickle;
  EXPECT_NE(pickle.find(" states 1895825408 bytes, the record holds "), std::string::npos)
      << pickle;
  // The zip directory's first entry stating 1 GB uncompressed (its stored size is 4 bytes on).
  const std::size_t directory = good.find("PK\x01\x02");
  ASSERT_NE(directory, std::string::npos);
  bad = good;
  bad.replace(directory + 24, 4, std::string("\x00\x00\x00\x40", 4));
  const std::string zip = load_with(bad);
  EXPECT_NE(zip.find("/data/0' states 1073741824 bytes stored in "), std::string::npos) << zip;
  EXPECT_EQ(load_with(good), "loaded");
  std::filesystem::remove(path);
}

GTEST_TEST(CalibNet, SeededInitialisationIsReproducible) {
  torch::set_num_threads(1);
  CalibNet a, b, c;
  a->Initialise(9);
  b->Initialise(9);
  c->Initialise(10);
  const auto pa = a->parameters(), pb = b->parameters(), pc = c->parameters();
  bool all_equal = true, any_differs = false;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    all_equal = all_equal && torch::equal(pa[i], pb[i]);
    any_differs = any_differs || !torch::equal(pa[i], pc[i]);
  }
  EXPECT_TRUE(all_equal);
  EXPECT_TRUE(any_differs);
  // Orthogonal rows: W W^T = I for a wide matrix.
  const torch::Tensor w = a->head[0]->as<torch::nn::Linear>()->weight;  // 512 x 100
  const torch::Tensor gram = torch::mm(w.t(), w);
  EXPECT_LT((gram - torch::eye(100)).abs().max().item<double>(), 1e-4);
}

GTEST_TEST(Loss, EuclideanAndGeodesic) {
  const torch::Tensor q = torch::tensor({{1.0, 0.0, 0.0, 0.0}});
  EXPECT_NEAR(EuclideanLoss(torch::tensor({{0.0, 1.0, 0.0, 0.0}}), q).item<double>(),
              std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(EuclideanLoss(q, q).item<double>(), 0.0, 1e-7);
  // Per-axis weights scale the x (tilt), y (pan) and z (roll) components' errors.
  const torch::Tensor rolled = torch::tensor({{1.0, 0.0, 0.0, 0.1}});
  const torch::Tensor level = torch::tensor({{1.0, 0.0, 0.0, 0.0}});
  EXPECT_NEAR(EuclideanLoss(rolled, level).item<double>(), 0.1, 1e-7);
  EXPECT_NEAR(EuclideanLoss(rolled, level, {1, 1, 3}).item<double>(), 0.3, 1e-7);
  EXPECT_NEAR(EuclideanLoss(rolled, level, {3, 3, 1}).item<double>(), 0.1, 1e-7);
  // Geodesic: -q is the same rotation, so no loss; a scaled q costs only alpha |1 - norm|.
  EXPECT_NEAR(GeodesicLoss(-q, q).item<double>(), 0.0, 1e-7);
  EXPECT_NEAR(GeodesicLoss(2 * q, q, 0.005).item<double>(), 0.005, 1e-7);
}

}  // namespace
}  // namespace radcam::train
