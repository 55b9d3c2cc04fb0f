name: p
steps:
  - {title: "${", run: [scenario]}
