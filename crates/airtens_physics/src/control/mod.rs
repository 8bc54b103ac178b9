//! Controllers' maths, without Bevy (the plugin runs them as components):
//!
//! - [`pid`]: a PID with output limits and anti-windup, and the
//!   steering-angle hold built on it;
//! - [`guidance`]: where a kite is on the wind window, a figure-eight path
//!   and the course controller that follows it;
//! - [`eight_score`]: how well a flown track follows a figure-eight;
//! - [`park`]: steering a kite to a point of the window where it hangs
//!   (the depowered phases of a pumping cycle);
//! - [`pumping`]: the pumping cycle of airborne wind energy (reel-out in
//!   figure-eights, depowered reel-in) and its winch set points.

pub mod eight_score;
pub mod guidance;
pub mod park;
pub mod pid;
pub mod pumping;
