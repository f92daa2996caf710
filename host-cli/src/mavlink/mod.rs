//! MAVLink 2 hardware/software in the loop: the simulator side of PX4-style flight computers
//! (HIL_SENSOR, HIL_GPS, HIL_STATE_QUATERNION out; HIL_ACTUATOR_CONTROLS in), over the link's
//! transports (UDP, TCP as client or as PX4's SITL server, serial).

pub mod frame;
pub mod hil;
pub mod messages;
