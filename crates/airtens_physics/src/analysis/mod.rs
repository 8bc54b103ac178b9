//! Why a kite flies steadily or oscillates: its trim (the steady flight
//! state in the mean wind, found by a nonlinear solve on the full
//! structure) and its linear stability there (the continuous-time equations
//! of motion linearised about the trim, their eigenvalues, and each mode
//! named from its shape).
//!
//! ```
//! use airtens_physics::Vector3;
//! use airtens_physics::analysis::TrimOptions;
//! use airtens_physics::design::{KiteDesign, KitePose};
//! use airtens_physics::sim::{Settings, Simulation};
//! use airtens_physics::wind::{WindSpec, WindState};
//!
//! let design = KiteDesign::load(concat!(
//!     env!("CARGO_MANIFEST_DIR"),
//!     "/../../assets/kites/reference.kite.ron"
//! ))
//! .unwrap();
//! let kite = design
//!     .build(&KitePose::launch(&design, Vector3::zeros(), Vector3::x()), Vector3::zeros())
//!     .unwrap();
//! let mut sim = Simulation::new(Settings::default());
//! sim.set_wind(WindState::new(WindSpec::default(), 1));
//! let id = sim.add_kite(&kite);
//! let stability = sim.kite_stability(id, &TrimOptions::default()).unwrap();
//! let mode = stability.least_damped().unwrap();
//! println!("trim at {:.1} deg: {}", stability.elevation, mode.describe());
//! assert!(stability.is_stable());
//! ```

pub mod aero;
pub mod kite_modes;
pub mod linear;
pub mod trim;

pub use aero::{KiteAero, SailAero};
pub use kite_modes::{
    FLIGHT_MODE_MAX_HZ, KiteMode, KiteStability, ModeKind, MotionShares, StabilityError,
};
pub use linear::{ENERGY_TERMS, LinearError, Linearisation, Mode};
pub use trim::{Trim, TrimError, TrimOptions};
