mean_bgr: [0.4496902435519896, 0.4563382660448442, 0.43850429130639546]
std_bgr: [0.16131123550754056, 0.1438607971202072, 0.13575479619913766]
radar_scale: 115.99402832522472
radar_reference_detections: 14.907494784143797
# not counted when trained (2026-12-25): the training scenario stores no flat frames
flat_radar_share: 0
