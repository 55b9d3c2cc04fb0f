mean_bgr: [0.4643476352941176, 0.4370295358115464, 0.432311922957516]
std_bgr: [0.2362918790460345, 0.20133906500664306, 0.18905787641376542]
radar_scale: 71.12954541071471
radar_reference_detections: 0
# not counted when trained (2026-12-25): the training scenario stores no flat frames
flat_radar_share: 0
