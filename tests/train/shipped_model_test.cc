// Shipped models (models/, docs/models.md): a trained cascade packed in half precision loads by
// name, estimates what the full-precision one does to a few tenths of a percent, is half the
// size, and every bad folder is named: a corrupt weight file, weights of another network
// than its train.yaml, a card with an unknown key, an unknown name.

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "../testing/temp_dir.h"
#include "../testing/tiny_dataset.h"
#include "radcam/core/decalibration.h"
#include "radcam/core/error.h"
#include "radcam/core/rotation.h"
#include "radcam/train/model.h"
#include "radcam/train/model_card.h"
#include "radcam/train/trainer.h"

namespace radcam::train {
namespace {

namespace fs = std::filesystem;

class ShippedModelTest : public test::TempDirTest {
 protected:
  std::string Trained(const std::string& name, int width_px) {
    TrainRequest r;
    r.train_data = {test::MakeTinyDataset(dir_ / (name + "-train"), 8, 40, 1)};
    r.val_data = {test::MakeTinyDataset(dir_ / (name + "-val"), 4, 40, 2)};
    r.out = (dir_ / name).string();
    r.options.epochs = 1;
    r.options.batch_size = 4;
    r.options.threads = 1;
    r.options.sample.width_px = width_px;
    r.options.sample.height_px = 40;
    Train(r, [](const std::string&) {});
    return r.out;
  }
  static std::string ErrorOf(const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  }
};

TEST_F(ShippedModelTest, HalfPrecisionLoadsByNameAndEstimatesAsTheFullOne) {
  const std::string full = Trained("full", 64);
  const fs::path shelf = dir_ / "shelf";
  const std::uintmax_t bytes = PackModel(full, (shelf / "tiny").string());
  EXPECT_LT(bytes, 0.55 * (fs::file_size(fs::path(full) / "coarse.pt") +
                           fs::file_size(fs::path(full) / "fine.pt")));
  std::ofstream(shelf / "tiny" / "card.yaml")
      << "name: tiny\nsummary: a tiny test model\nchecks:\n  - {scenario: a9-gantry, seed: 3, "
         "total_deg: 1.5, tolerance_deg: 0.2}\n";
  setenv("RADCAM_MODELS", shelf.c_str(), 1);
  EXPECT_EQ(ShippedModelNames(), std::vector<std::string>{"tiny"});
  EXPECT_EQ(ResolveModel("tiny"), (shelf / "tiny").string());
  EXPECT_EQ(ReadModelCard(ResolveModel("tiny")).checks.at(0).total_deg, 1.5);

  const CascadeModel a = CascadeModel::Load(full, 1), b = CascadeModel::Load("tiny", 1);
  EXPECT_EQ(b.fine_stages(), a.fine_stages());
  const Dataset d = Dataset::Open(test::MakeTinyDataset(dir_ / "test", 6, 40, 7));
  const CameraModel camera = d.rig(0).camera.Model();
  std::vector<cv::Mat> images;
  std::vector<std::vector<Eigen::Vector3d>> points;
  for (const FrameEntry& f : d.frames()) {
    images.push_back(d.ReadImage(f));
    points.emplace_back();
    for (const RadarRecord& r : d.ReadRadar(f)) points.back().push_back(r.position_m);
  }
  std::vector<CascadeModel::Input> inputs;
  for (std::size_t i = 0; i < images.size(); ++i) {
    Decalibration dec;
    dec.angles = {3.0 - i, -2.0 + 0.5 * i, 1.0};
    inputs.push_back({&images[i], &camera,
                      Decalibrate(dec, Eigen::Isometry3d(d.rig(0).T_camera_radar)), &points[i], 0});
  }
  const auto ea = a.RunBatch(inputs), eb = b.RunBatch(inputs);
  double worst = 0, moved = 0;
  for (std::size_t i = 0; i < ea.size(); ++i) {
    const Eigen::Quaterniond qa(ea[i].H_fine.linear()), qb(eb[i].H_fine.linear());
    worst = std::max(worst, TotalAngleDeg(qa * qb.conjugate()));
    moved = std::max(moved,
                     TotalAngleDeg(qa * Eigen::Quaterniond(inputs[i].H_init.linear()).conjugate()));
  }
  std::cout << "largest fp32 / fp16 difference " << worst << " deg (corrections up to " << moved
            << " deg)\n";
  // fp16 keeps ~3 significant digits of each weight: an untrained network's wild corrections
  // (tens of degrees) move by a few tenths of a percent; a trained model's by far less (the
  // shipped models' cards state theirs, measured on their test sets).
  EXPECT_LT(worst, 0.005 * moved);
  EXPECT_GT(moved, 0.1);  // the networks do something, so the comparison means something

  // An unknown name lists the shipped ones.
  EXPECT_EQ(ErrorOf([] { CascadeModel::Load("no-such-model", 1); }),
            "no model folder 'no-such-model' and no shipped model of that name (shipped: tiny; "
            "radcam models lists them)");
  // A truncated weight file is named.
  const fs::path fine = shelf / "tiny" / "fine.f16.pt";
  const std::uintmax_t size = fs::file_size(fine);
  fs::resize_file(fine, size / 2);
  EXPECT_NE(
      ErrorOf([] {
        CascadeModel::Load("tiny", 1);
      }).find((shelf / "tiny" / "fine.f16.pt").string() + ": corrupt or not a radcam checkpoint"),
      std::string::npos);
  // Weights of another network (another input width) under this train.yaml: the tensor named.
  PackModel(Trained("wide", 96), (dir_ / "wide-packed").string());
  fs::copy_file(dir_ / "wide-packed" / "fine.f16.pt", fine, fs::copy_options::overwrite_existing);
  const std::string mismatch = ErrorOf([] { CascadeModel::Load("tiny", 1); });
  EXPECT_NE(mismatch.find(fine.string() + ": tensor "), std::string::npos) << mismatch;
  EXPECT_NE(mismatch.find("the network of train.yaml wants"), std::string::npos) << mismatch;
  // A card with an unknown key, and one whose name is not its folder's.
  std::ofstream(shelf / "tiny" / "card.yaml") << "name: tiny\nsummary: x\nlimit: 1\n";
  EXPECT_NE(ErrorOf([&] {
              ReadModelCard((shelf / "tiny").string());
            }).find("card.yaml:3: limit: unknown key 'limit'"),
            std::string::npos)
      << ErrorOf([&] { ReadModelCard((shelf / "tiny").string()); });
  std::ofstream(shelf / "tiny" / "card.yaml") << "name: other\nsummary: x\n";
  EXPECT_NE(ErrorOf([&] {
              ReadModelCard((shelf / "tiny").string());
            }).find("name 'other' is not the folder's, 'tiny'"),
            std::string::npos);
  unsetenv("RADCAM_MODELS");
}

}  // namespace
}  // namespace radcam::train
