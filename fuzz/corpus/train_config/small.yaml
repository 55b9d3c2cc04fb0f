epochs: 5
sample: {width_px: 480, height_px: 300}
