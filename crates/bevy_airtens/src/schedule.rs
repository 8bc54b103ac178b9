//! The system sets, the substep schedule and the system that drives it.

use crate::buffers::SimulationBuffers;
use crate::clock::SimulationClock;
use crate::settings::PhysicsSettings;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;

/// The plugin's sets in its fixed schedule, chained in this order.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PhysicsSet {
    /// Rebuild the layout if elements changed; copy components into the arrays.
    /// Steering systems go before this set.
    Prepare,
    /// Run [`PhysicsSubstep`] once per substep.
    Step,
    /// Copy the arrays back into components and `Transform`; send messages.
    Writeback,
}

/// The sets of [`PhysicsSubstep`], chained in this order.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SubstepSet {
    /// Motors change cable rest lengths; tethers reel.
    Actuate,
    /// The wind is sampled.
    Wind,
    /// Forces are accumulated (see [`ForceSet`]).
    Forces,
    /// Symplectic Euler step.
    Integrate,
    /// Ground contact.
    Contacts,
    /// Non-finite states are caught and their structures frozen.
    Validate,
}

/// The force sets inside [`SubstepSet::Forces`], chained in this order. A
/// custom force system goes in any of them (or after `Tether`) and adds to
/// [`SimulationBuffers`].
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ForceSet {
    /// Forces start from each particle's external force.
    Clear,
    /// `m g`.
    Gravity,
    /// Rod segments, end dampers and cables.
    Springs,
    /// Rod bending.
    Bending,
    /// Foil lift and drag.
    Aero,
    /// Tethers.
    Tether,
}

/// How many systems the plugin itself puts in [`PhysicsSubstep`].
#[derive(Resource, Clone, Copy, Debug)]
pub(crate) struct BuiltinSubsteps(pub usize);

/// The schedule run once per physics substep.
#[derive(ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
pub struct PhysicsSubstep;

/// Runs this tick's substeps: `substeps` per tick at a time scale of 1, and
/// proportionally more or fewer otherwise (the step stays the same).
pub(crate) fn run_substeps(world: &mut World) {
    let tick = world.resource::<Time>().delta_secs_f64();
    if tick <= 0.0 {
        return;
    }
    let mut settings = world.resource_mut::<PhysicsSettings>();
    let substeps = settings.substeps.max(1);
    let single = std::mem::take(&mut settings.single_step);
    let (paused, scale) = (settings.paused, settings.time_scale.max(0.0));
    let dt = tick / substeps as f64;
    let mut clock = world.resource_mut::<SimulationClock>();
    let steps = if paused {
        if single { substeps as u64 } else { 0 }
    } else {
        clock.pending_steps += scale * substeps as f64;
        let whole = clock.pending_steps.floor();
        clock.pending_steps -= whole;
        whole as u64
    };
    clock.dt = dt;
    // Warn once per combination of step and structures that exceeds the bound.
    let over = dt > clock.stable_dt;
    if over && clock.warned_for != (dt, clock.stable_dt) {
        warn!(
            "physics step {:.3e} s exceeds the explicit stability estimate {:.3e} s: raise \
             PhysicsSettings::substeps or the fixed rate",
            dt, clock.stable_dt
        );
    }
    clock.warned_for = if over {
        (dt, clock.stable_dt)
    } else {
        (0.0, 0.0)
    };
    world.resource_mut::<SimulationBuffers>().dt = dt;
    // With only the built-in systems in the substep schedule, run them
    // directly: the scheduler's cost per substep is then gone.
    let builtin = world.resource::<BuiltinSubsteps>().0;
    let fused = world
        .resource::<Schedules>()
        .get(PhysicsSubstep)
        .is_some_and(|s| s.systems_len() == builtin);
    let islands = if fused && steps > 0 {
        crate::islands::run_tick_in_islands(world, steps, dt)
    } else {
        0
    };
    world.resource_mut::<SimulationClock>().islands = islands;
    if islands > 0 {
        let mut clock = world.resource_mut::<SimulationClock>();
        clock.steps += steps;
        clock.time = clock.steps as f64 * dt;
        return;
    }
    for _ in 0..steps {
        if fused {
            SimulationBuffers::fused_substep(world);
        } else {
            world.run_schedule(PhysicsSubstep);
        }
        let mut clock = world.resource_mut::<SimulationClock>();
        clock.steps += 1;
        clock.time = clock.steps as f64 * dt;
    }
}
