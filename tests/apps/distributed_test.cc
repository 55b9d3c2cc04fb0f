// radcam train over c10d end to end: real processes meeting over TCP on 127.0.0.1, started the
// way torchrun starts them (RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT).

#include <filesystem>
#include <fstream>
#include <memory>

#include <gtest/gtest.h>

#include "../testing/process.h"
#include "../testing/temp_dir.h"
#include "../testing/tiny_dataset.h"
#include "radcam/core/csv.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

class DistributedTrainTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    test::MakeTinyDataset(dir_ / "train", 13, 40, 1);
    test::MakeTinyDataset(dir_ / "val", 5, 40, 2);
    std::ofstream(dir_ / "train.yaml") << "batch_size: 3\nthreads: 1\nsample: {width_px: 64, "
                                          "height_px: 40}\n";
    port_ = test::FreeLocalPort();
  }
  std::string TrainCommand(const std::string& extra = "") const {
    return std::string(RADCAM_BINARY) + " train --data " + (dir_ / "train").string() + " --val " +
           (dir_ / "val").string() + " --out " + (dir_ / "model").string() + " --config " +
           (dir_ / "train.yaml").string() + " " + extra;
  }
  // Rank `rank` of `size`, started like torchrun starts it.
  std::unique_ptr<test::ChildProcess> Rank(int rank, int size, const std::string& extra = "",
                                           int timeout_s = 60) {
    return std::make_unique<test::ChildProcess>(
        TrainCommand(extra),
        std::vector<std::string>{"RANK=" + std::to_string(rank),
                                 "WORLD_SIZE=" + std::to_string(size), "MASTER_ADDR=127.0.0.1",
                                 "MASTER_PORT=" + std::to_string(port_),
                                 "RADCAM_RENDEZVOUS_TIMEOUT_S=" + std::to_string(timeout_s)},
        (dir_ / ("rank" + std::to_string(rank) + ".log")).string());
  }
  std::size_t LogRows(const std::string& stage) const {
    return CsvTable::Read((dir_ / "model" / stage / "log.csv").string()).rows();
  }
  int port_ = 0;
};

TEST_F(DistributedTrainTest, TwoRanksTrainOneModelAndResume) {
  {
    auto r0 = Rank(0, 2, "--epochs 2"), r1 = Rank(1, 2, "--epochs 2");
    ASSERT_EQ(r1->Wait(240), 0) << r1->Output();
    ASSERT_EQ(r0->Wait(60), 0) << r0->Output();
    const std::string log = r0->Output();
    // 13 frames, one sample each, minus the ones the paper's filter drops: each rank trains on
    // half of them, 3 per batch, 6 per optimiser step.
    EXPECT_NE(log.find("distributed: 2 ranks (torchrun variables, c10d over Gloo, rendezvous at "
                       "127.0.0.1:" +
                       std::to_string(port_) + "); each rank trains on "),
              std::string::npos)
        << log;
    EXPECT_NE(log.find(" in batches of 3 (6 per optimiser step)"), std::string::npos) << log;
    EXPECT_NE(log.find("fine epoch 2/2"), std::string::npos) << log;
    EXPECT_EQ(r1->Output(), "");  // rank 1 logs nothing and writes nothing
    for (const char* f : {"coarse.pt", "fine.pt", "normalisation.yaml", "train.yaml",
                          "learning_curves.png", "coarse/last.pt", "fine/state.yaml"})
      EXPECT_TRUE(fs::exists(dir_ / "model" / f)) << f;
    EXPECT_EQ(LogRows("coarse"), 2u);
    EXPECT_EQ(LogRows("fine"), 2u);
  }
  // --resume with more epochs continues both stages on both ranks.
  auto r0 = Rank(0, 2, "--epochs 3 --resume"), r1 = Rank(1, 2, "--epochs 3 --resume");
  ASSERT_EQ(r1->Wait(240), 0) << r1->Output();
  ASSERT_EQ(r0->Wait(60), 0) << r0->Output();
  EXPECT_NE(r0->Output().find("coarse: resuming after epoch 2"), std::string::npos);
  EXPECT_EQ(LogRows("coarse"), 3u);
  EXPECT_EQ(LogRows("fine"), 3u);
}

TEST_F(DistributedTrainTest, AMissingRankFailsWithinTheTimeoutNamingIt) {
  auto r0 = Rank(0, 3, "--epochs 1", 2);
  ASSERT_EQ(r0->Wait(60), 1) << r0->Output();
  EXPECT_NE(r0->Output().find("rendezvous at 127.0.0.1:" + std::to_string(port_) +
                              ": rank 0 of 3 waited 2 s (RADCAM_RENDEZVOUS_TIMEOUT_S) for ranks "
                              "1, 2, which did not join"),
            std::string::npos)
      << r0->Output();
  EXPECT_FALSE(fs::exists(dir_ / "model" / "coarse.pt"));
}

TEST_F(DistributedTrainTest, ARankThatDiesMakesTheOthersFail) {
  auto r0 = Rank(0, 2, "--epochs 50", 20), r1 = Rank(1, 2, "--epochs 50", 20);
  ASSERT_TRUE(r0->WaitForOutput("coarse epoch 1/50", 240)) << r0->Output();
  r1->Kill();
  // Rank 0 notices at its next collective (a closed connection, or the 20 s timeout at worst).
  EXPECT_EQ(r0->Wait(120), 1) << r0->Output();
  EXPECT_NE(r0->Output().find("rank 0 of 2 lost the other ranks during "), std::string::npos)
      << r0->Output();
}

// The replica check fires: a rank whose optimiser takes other steps (another learning rate,
// as a rank started with another config would) drifts from rank 0 after the averaged gradients,
// and both stop after the first epoch naming the ranks' differing weights; no model is written.
// Run with the same config, the same two ranks pass the check every epoch (the test above).
TEST_F(DistributedTrainTest, RanksWhoseWeightsDifferStopAfterTheEpoch) {
  auto r0 = Rank(0, 2, "--epochs 2"), r1 = Rank(1, 2, "--epochs 2 --set learning_rate=0.01");
  EXPECT_EQ(r1->Wait(240), 1) << r1->Output();
  EXPECT_EQ(r0->Wait(60), 1) << r0->Output();
  EXPECT_NE(r0->Output().find("distributed training: the ranks' weights differ after epoch 1"),
            std::string::npos)
      << r0->Output();
  EXPECT_FALSE(fs::exists(dir_ / "model" / "fine.pt"));
}

}  // namespace
}  // namespace radcam
