// Generated from footwork_embed::codes (the one definition of the state's codes, the C
// library's, the Python package's and the wasm buffers'); do not edit. Regenerate with:
//   FOOTWORK_BLESS=1 cargo test --release -p footwork-wasm --test codes_ts

/** Each enumeration's codes by value name, as `ff_codes` writes them. */
export const CODES = {
  phase: { standing: 0, stepping: 1, flight: 2 },
  foot: { left: 0, right: 1 },
  gait: { standing: 0, walking: 1, running: 2 },
  contact: { stance: 0, swing: 1, flight: 2 },
  support: { ground: -1 },
  event_kind: { touchdown: 0, lift_off: 1 },
} as const;
