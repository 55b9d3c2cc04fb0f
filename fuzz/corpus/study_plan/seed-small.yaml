name: p
variables: [a=1]
profiles:
  - {name: q, set: [a=2]}
steps:
  - {title: "t ${a}", run: [scenario, "${a}"], creates: "${out}/x"}
index:
  - {excerpt: "${out}/x", prefixes: [a]}
  - {timings: true}
