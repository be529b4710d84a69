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
  state: { walking: 0, running: 1, falling: 2, lying: 3, getting_up: 4 },
  fall_kind: { forward: 0, backward: 1, left: 2, right: 3, sit: 4 },
  lying_pose: { face_down: 0, face_up: 1, on_left_side: 2, on_right_side: 3, sitting: 4 },
  get_up_stage: { roll: 0, place_hands: 1, push_up: 2, sit_up: 3, kneel: 4, stand: 5 },
  limit: { none: 0, leg_speed: 1, footholds: 2, stairs: 3, slope: 4, turn: 5, acceleration: 6, deceleration: 7 },
} as const;
