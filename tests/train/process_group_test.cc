// c10d for real: two ranks in two threads of this process, meeting over TCP on 127.0.0.1.

#include "../../train/src/process_group.h"

#include <chrono>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "../testing/process.h"
#include "radcam/core/error.h"

namespace radcam::train {
namespace {

World RankOf(int rank, int size, int port, double timeout_s = 30) {
  World w;
  w.rank = rank;
  w.size = size;
  w.master_addr = "127.0.0.1";
  w.master_port = port;
  w.timeout_s = timeout_s;
  w.launcher = "test";
  return w;
}

// Runs `body(group)` on two ranks at once; returns what each returned.
template <class Body>
auto OnTwoRanks(Body body) {
  const int port = test::FreeLocalPort();
  auto run = [&](int rank) { return body(*ProcessGroup::Connect(RankOf(rank, 2, port))); };
  auto one = std::async(std::launch::async, run, 1);
  auto zero = run(0);
  return std::make_pair(std::move(zero), one.get());
}

GTEST_TEST(ProcessGroup, AllreduceMeanAveragesEveryTensorIdenticallyOnEveryRank) {
  auto [r0, r1] = OnTwoRanks([](ProcessGroup& g) {
    std::vector<torch::Tensor> t{torch::full({2, 3}, 1.0 + 2 * g.rank()),
                                 torch::arange(4, torch::kFloat) * (g.rank() + 1)};
    g.AllreduceMean(t, "test");
    return t;
  });
  EXPECT_TRUE(torch::equal(r0[0], torch::full({2, 3}, 2.0)));
  EXPECT_TRUE(torch::allclose(r0[1], torch::arange(4, torch::kFloat) * 1.5));
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(torch::equal(r0[i], r1[i]));
}

GTEST_TEST(ProcessGroup, BroadcastGivesRankZerosValuesEvenToChannelsLastTensors) {
  // Values from the rank, not from torch's global generator: the two ranks are threads of one
  // process here, and seeding that generator from both raced (CI once saw rank 1's draw on rank 0).
  auto values = [](int rank) {
    return torch::arange(120, torch::kFloat).reshape({2, 3, 4, 5}) * (rank + 1) + 0.5;
  };
  auto [r0, r1] = OnTwoRanks([&](ProcessGroup& g) {
    std::vector<torch::Tensor> t{values(g.rank()).contiguous(at::MemoryFormat::ChannelsLast),
                                 torch::tensor({g.rank()}, torch::kLong)};
    g.Broadcast(t, "test");
    return t;
  });
  EXPECT_TRUE(torch::equal(r0[0], r1[0]));
  EXPECT_TRUE(r1[0].is_contiguous(at::MemoryFormat::ChannelsLast));
  EXPECT_EQ(r1[1].item<long>(), 0);
  EXPECT_TRUE(torch::equal(r1[0], values(0)));
}

GTEST_TEST(ProcessGroup, MinMaxAndSum) {
  auto [r0, r1] = OnTwoRanks([](ProcessGroup& g) {
    torch::Tensor lo = torch::tensor({1.0 * g.rank()}, torch::kDouble), hi = lo.clone(),
                  sum = lo.clone();
    g.AllreduceMin(lo, "test");
    g.AllreduceMax(hi, "test");
    g.AllreduceSum(sum, "test");
    g.Barrier("test");
    return std::vector<double>{lo.item<double>(), hi.item<double>(), sum.item<double>()};
  });
  EXPECT_EQ(r0, (std::vector<double>{0, 1, 1}));
  EXPECT_EQ(r1, r0);
}

GTEST_TEST(ProcessGroup, AMissingRankIsNamedAfterTheTimeout) {
  const int port = test::FreeLocalPort();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    ProcessGroup::Connect(RankOf(0, 3, port, 1));
    FAIL() << "no rendezvous error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "rendezvous at 127.0.0.1:" + std::to_string(port) +
                  ": rank 0 of 3 waited 1 s (RADCAM_RENDEZVOUS_TIMEOUT_S) for ranks 1, 2, which "
                  "did not join (not started, or started with another MASTER_ADDR, MASTER_PORT or "
                  "WORLD_SIZE)");
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
}

GTEST_TEST(ProcessGroup, NoRankZeroIsNamed) {
  const int port = test::FreeLocalPort();
  try {
    ProcessGroup::Connect(RankOf(1, 2, port, 1));
    FAIL() << "no rendezvous error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rendezvous: rank 1 of 2 found no rank 0 at 127.0.0.1:" +
                                         std::to_string(port) + " within 1 s"),
              std::string::npos)
        << e.what();
  }
}

GTEST_TEST(ProcessGroup, RankSharesAreDisjointAndEqual) {
  std::vector<int> order(11);
  for (int i = 0; i < 11; ++i) order[i] = 100 + i;
  const auto a = RankShare(order, 0, 3), b = RankShare(order, 1, 3), c = RankShare(order, 2, 3);
  EXPECT_EQ(a, (std::vector<int>{100, 103, 106}));
  EXPECT_EQ(b, (std::vector<int>{101, 104, 107}));
  EXPECT_EQ(c, (std::vector<int>{102, 105, 108}));
  EXPECT_EQ(RankShare(order, 0, 1), order);
}

}  // namespace
}  // namespace radcam::train
