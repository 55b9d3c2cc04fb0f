mean_bgr: [0.4511138406318084, 0.43908393218954384, 0.4256197935457526]
std_bgr: [0.18143001329341907, 0.1591967460635848, 0.15018989366408297]
radar_scale: 31.280405130644215
radar_reference_detections: 0
# not counted when trained (2026-12-25): scenarios/ego-nuscenes.yaml stores every frame flat (zero_z)
flat_radar_share: 1
