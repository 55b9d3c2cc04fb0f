mean_bgr: [0.5301153499854765, 0.5285719734713147, 0.5026694007588981]
std_bgr: [0.14940873168725843, 0.12485399531766216, 0.11610409914001521]
radar_scale: 134.70189517771087
radar_reference_detections: 0
# not counted when trained (2026-12-25): the training scenario stores no flat frames
flat_radar_share: 0
