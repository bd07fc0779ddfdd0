//! Keys of the `lqr` and `mpc` laws over an actuator's force loop: the law's own
//! sample rate, and the inner loop's gains, which are the keys of the loops they reuse (the
//! Zhang feedback-linearising loop on `quarter-car-force-actuator`, the Alleyne–Hedrick sliding
//! force tracking on `quarter-car-hydraulic`).

use super::super::alleyne_hedrick::CTRL_FORCE_TRACKING;
use super::super::two_loop::keys as two_loop;
use crate::scenario::keys::{Default, Key, join, named, pos};

/// The LQ law's sample rate over an inner loop, Hz.
pub const OUTER_RATE: Key = pos(
    "outer_rate",
    "Hz",
    1e7,
    Default::Optional,
    "sample rate of the lqr/mpc law over an inner force loop (which runs at `rate`); `rate` must be a whole multiple (default: `rate`)",
);

/// Keys of the fast-valve force loop.
pub const LINEARISING: [Key; 4] = two_loop::INNER;

/// Keys of the sliding force loop (the force-tracking keys after `c_sky`).
pub const SLIDING: [Key; 4] = [
    *named(CTRL_FORCE_TRACKING, "sliding_gain"),
    *named(CTRL_FORCE_TRACKING, "valve"),
    *named(CTRL_FORCE_TRACKING, "valve_gain"),
    *named(CTRL_FORCE_TRACKING, "valve_filter"),
];

/// Every inner-loop key, appended to the `lqr` and `mpc` keys.
pub const ALL: [Key; 9] = join(&join::<5>(&[OUTER_RATE], &LINEARISING), &SLIDING);
