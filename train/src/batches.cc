#include "batches.h"

#include <algorithm>
#include <numeric>

#include "radcam/core/rotation.h"
#include "tensors.h"

namespace radcam::train {

Batch MakeBatch(const RgbSource& rgb, const std::vector<Item>& items, const std::vector<int>& index,
                std::size_t begin, std::size_t end, const Normalisation& n) {
  const int B = static_cast<int>(end - begin);
  const int H = items[index[begin]].radar.height, W = items[index[begin]].radar.width;
  Batch b;
  const bool cached = rgb.features.defined();
  if (!cached) b.rgb = EmptyImageBatch(B, H, W, rgb.channels_last);
  b.radar = torch::empty({B, 1, H, W});
  b.label = torch::empty({B, 4});
  std::vector<int64_t> frame_ids;
  for (int k = 0; k < B; ++k) {
    const Item& it = items[index[begin + k]];
    if (cached) {
      frame_ids.push_back(it.frame);
    } else {
      FillImage((*rgb.frames)[it.frame].image, n, b.rgb[k]);
    }
    it.radar.Fill(n.RadarFactor(it.projected), b.radar[k]);
    const Eigen::Quaterniond q = CanonicalQuaternion(it.label);
    b.label[k] = torch::tensor({static_cast<float>(q.w()), static_cast<float>(q.x()),
                                static_cast<float>(q.y()), static_cast<float>(q.z())});
  }
  if (cached) b.rgb = rgb.features.index_select(0, torch::tensor(frame_ids));
  return b;
}

std::vector<Eigen::Quaterniond> Predict(CalibNet& net, const RgbSource& rgb,
                                        const std::vector<Item>& items, const Normalisation& n,
                                        int batch, const torch::Device& device) {
  torch::NoGradGuard no_grad;
  net->eval();
  std::vector<int> order(items.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<Eigen::Quaterniond> out;
  for (std::size_t b = 0; b < order.size(); b += batch) {
    const Batch x = MakeBatch(rgb, items, order, b, std::min(order.size(), b + batch), n);
    const torch::Tensor q =
        (rgb.features.defined() ? net->ForwardFromRgbFeatures(x.rgb.to(device), x.radar.to(device))
                                : net->forward(x.rgb.to(device), x.radar.to(device)))
            .to(torch::kCPU)
            .to(torch::kDouble);
    auto a = q.accessor<double, 2>();
    for (int k = 0; k < q.size(0); ++k) out.emplace_back(a[k][0], a[k][1], a[k][2], a[k][3]);
  }
  return out;
}

}  // namespace radcam::train
