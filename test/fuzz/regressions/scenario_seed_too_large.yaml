# The scenario fuzzer's finding (session 5): a seed beyond what uint64 holds (2e49) was cast from
# double without a check, undefined behaviour (UBSan: float-cast-overflow). Now refused.
name: seed_too_large
seed: 19999999999999999999999999999999999999999999999991
start: {x: 1.0, y: 1.0, theta_deg: 0}
speed: 0.15
segments:
  - {straight: 1.0}
