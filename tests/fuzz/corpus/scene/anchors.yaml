agents: &a {count: 10}
time: {steps: 5, dt: 1.0e-3, seed: 7}
