mean_bgr: [0.45570961028050105, 0.4426632599264698, 0.4289333969498902]
std_bgr: [0.22792897631315318, 0.2091057263748132, 0.20008471660400454]
radar_scale: 66.12713163259403
radar_reference_detections: 0
# not counted when trained (2026-12-25): scenarios/ego-perspectives.yaml draws zero_z from {true, false} per episode
flat_radar_share: 0.5
