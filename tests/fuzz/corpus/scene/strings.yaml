name: "caf\u00e9 \x80 run"
figure:
  caption: "a \"quoted\" \\ caption\N\L"
  steps: [0, 10]
  columns: 2
time:
  steps: 10
