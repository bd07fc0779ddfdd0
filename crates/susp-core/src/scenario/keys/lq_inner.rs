//! Keys of the `lqr` and `mpc` laws over an actuator's force loop (issue 8): the law's own
//! sample rate, and the inner loop's gains, which are the keys of the loops they reuse (the
//! seed-002 feedback-linearising loop on `quarter-car-force-actuator`, the seed-001 sliding
//! force tracking on `quarter-car-hydraulic`).

use super::{CTRL_FORCE_TRACKING, Default, Key, pos, two_loop};

/// The LQ law's sample rate over an inner loop, Hz.
pub const OUTER_RATE: Key = pos(
    "outer_rate",
    "Hz",
    1e7,
    Default::Optional,
    "sample rate of the lqr/mpc law over an inner force loop (which runs at `rate`); `rate` must be a whole multiple (default: `rate`)",
);

/// Keys of the fast-valve force loop.
pub const LINEARISING: [Key; 4] = [
    two_loop::LAMBDA_T,
    two_loop::LAMBDA_C,
    two_loop::K_C,
    two_loop::F_MAX_RATIO,
];

/// Keys of the sliding force loop (the force-tracking keys after `c_sky`).
pub const SLIDING: [Key; 4] = [
    CTRL_FORCE_TRACKING[1],
    CTRL_FORCE_TRACKING[2],
    CTRL_FORCE_TRACKING[3],
    CTRL_FORCE_TRACKING[4],
];

/// Every inner-loop key, appended to the `lqr` and `mpc` keys.
pub const ALL: [Key; 9] = join(&join::<5>(&[OUTER_RATE], &LINEARISING), &SLIDING);

/// `a` followed by `b` (N = a.len() + b.len(), checked at compile time).
pub const fn join<const N: usize>(a: &[Key], b: &[Key]) -> [Key; N] {
    assert!(a.len() + b.len() == N, "join: N must be the total length");
    let mut out = [OUTER_RATE; N];
    let mut i = 0;
    while i < N {
        out[i] = if i < a.len() { a[i] } else { b[i - a.len()] };
        i += 1;
    }
    out
}
