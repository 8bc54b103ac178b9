//! Members near failure, marked in the 3-D view: each tick's margins
//! (`KiteSample::margins`, `1 - load / limit`) turn a rod's tubes and a
//! cable's line orange below [`NEAR_FAILURE`] and red past its limit.

use bevy::platform::collections::HashMap;
use bevy::prelude::*;
use bevy_airtens::{Kite, KiteSample};

/// A margin below this share of the limit counts as near failure.
pub const NEAR_FAILURE: f64 = 0.25;

/// How near its limit a member is.
#[derive(Reflect, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MemberWarning {
    /// Margin below [`NEAR_FAILURE`].
    Near,
    /// Past the limit (margin below zero), or a margin that is not a number.
    Past,
}

impl MemberWarning {
    /// The warning for `margin`, if any.
    pub fn of(margin: f64) -> Option<MemberWarning> {
        if !margin.is_finite() || margin < 0.0 {
            Some(MemberWarning::Past)
        } else if margin < NEAR_FAILURE {
            Some(MemberWarning::Near)
        } else {
            None
        }
    }

    /// Its colour in the view.
    pub fn colour(self) -> Color {
        match self {
            MemberWarning::Near => Color::srgb(1.0, 0.55, 0.0),
            MemberWarning::Past => Color::srgb(1.0, 0.0, 0.0),
        }
    }
}

/// The rods and cables near failure now, by entity (the worst of a
/// member's limits).
#[derive(Resource, Reflect, Default, Debug)]
#[reflect(Resource)]
pub struct MemberWarnings(pub HashMap<Entity, MemberWarning>);

/// Finds each kite's members near failure from its last sample.
pub(crate) fn find_members_near_failure(
    mut warnings: ResMut<MemberWarnings>,
    kites: Query<(&Kite, &KiteSample)>,
    names: Query<&Name>,
) {
    warnings.0.clear();
    for (kite, sample) in &kites {
        for m in &sample.margins {
            let Some(warning) = MemberWarning::of(m.margin()) else {
                continue;
            };
            let rods = [kite.spine, kite.spar]
                .into_iter()
                .filter(|&r| names.get(r).is_ok_and(|n| n.as_str() == m.member));
            let cables = kite
                .cables
                .iter()
                .zip(&kite.cable_names)
                .filter(|(_, n)| **n == m.member)
                .map(|(&c, _)| c);
            for member in rods.chain(cables) {
                let worst = warnings.0.entry(member).or_insert(warning);
                if warning == MemberWarning::Past {
                    *worst = warning;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn margins_map_to_warnings_at_the_thresholds() {
        assert_eq!(MemberWarning::of(0.6), None);
        assert_eq!(MemberWarning::of(NEAR_FAILURE), None);
        assert_eq!(MemberWarning::of(0.2), Some(MemberWarning::Near));
        assert_eq!(MemberWarning::of(0.0), Some(MemberWarning::Near));
        assert_eq!(MemberWarning::of(-0.1), Some(MemberWarning::Past));
        assert_eq!(MemberWarning::of(f64::NAN), Some(MemberWarning::Past));
        assert_ne!(MemberWarning::Near.colour(), MemberWarning::Past.colour());
    }
}
