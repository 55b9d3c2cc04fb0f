# the training config of this model
epochs: 60
batch_size: 16
learning_rate: 0.002
lr_factor: 0.2
lr_patience_epochs: 5
early_stop_epochs: 10
divergence_factor: 2
training_divergence_factor: 2
loss: euclidean
geodesic_alpha: 0.005
loss_axis_weights: [1, 1, 1]
dropout: 0.5
samples_per_frame: 1
redraw_each_epoch: true
stage_budget_minutes: 0
progress_interval_s: 60
checkpoint_minutes: 10
fine_starts_from_coarse: true
fine_stages: 1
freeze_rgb_after_epochs: 0
camera_turn_deg: [0, 0, 0]
detection_dropout: 0
radar_per_detection: false
seed: 1
threads: 2
loader_threads: 1
device: cpu
compute:
  fast_paths: true
  precision: auto
sample:
  width_px: 240
  height_px: 150
  min_projected: 10
  max_draws: 5
  tilt_min_deg: -10
  tilt_max_deg: 10
  pan_min_deg: -10
  pan_max_deg: 10
  roll_min_deg: -5
  roll_max_deg: 5
  translation_m: 0.1
