//! The step check ([`dasmat_firmware_example::step`]) of the light twin compiled from its
//! definition file (`aircraft/twin.toml`) into constant data
//! ([`dasmat_firmware_example::aircraft::twin`]): two lagged engines and the fuel on board as a
//! state (15 states), its mass, c.g. and inertia computed from the fuel at every evaluation, the
//! engines burning it through their fuel-flow table. The point is level flight at 60 m/s,
//! 1000 m, near its trim, with 200 kg of fuel.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use dasmat_core::wind::WindInput;
use dasmat_firmware_example::aircraft::twin;
use dasmat_firmware_example::{stack, step};

/// The point (state), also used by the host's comparison (`tests/tests/fuel.rs`): V 60 m/s,
/// α = θ = 0.068 rad, H 1000 m, both thrusts 736 N, 200 kg of fuel.
pub const X0: [f32; twin::NX] = [
    60.0, 0.068, 0.0, 0.0, 0.0, 0.0, 0.0, 0.068, 0.0, 0.0, 0.0, 1000.0, 736.0, 736.0, 200.0,
];
/// The controls: elevator, aileron, rudder (rad), throttle, both failure inputs (-).
pub const U0: [f32; twin::NU] = [-0.0204, 0.0, 0.0, 0.265, 0.0, 0.0];

#[entry]
fn main() -> ! {
    stack::paint();
    let ac = twin::aircraft();
    step::run::<{ twin::NX }>(ac.name, |_t, x| ac.derivatives(x, &U0, &WindInput::CALM), X0)
}
