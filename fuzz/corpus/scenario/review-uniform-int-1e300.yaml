road:
  lanes_per_direction: {uniform_int: [1e300, 1e300]}
