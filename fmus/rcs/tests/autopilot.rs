//! The fuzzy autopilot's control surface (its closed-loop behaviour on the Mariner with the
//! healthy steering gear, run A1-1, is tested in the closed-loop crate).

use rcs::{AutopilotParams, control_surface};

#[test]
fn control_surface_is_sampled_on_the_requested_grid() {
    let p = AutopilotParams::default();
    let surface = control_surface(&p, 30.0, 1.5, 61, 31);
    assert_eq!(surface.heading_error_deg.len(), 61);
    assert_eq!(surface.yaw_rate_deg_s.len(), 31);
    assert_eq!(surface.rudder_deg.len(), 61);
    assert!(surface.rudder_deg.iter().all(|row| row.len() == 31));
    assert_eq!(surface.heading_error_deg[0], -30.0);
    assert_eq!(surface.heading_error_deg[60], 30.0);
    // Large error, no turn yet: full rudder toward the set course.
    assert_eq!(surface.rudder_deg[60][15], p.output_scale_deg);
    assert_eq!(surface.rudder_deg[0][15], -p.output_scale_deg);
    // On course and not turning: amidships (the trim comes from the integral, not the map).
    assert_eq!(surface.rudder_deg[30][15], 0.0);
    // Large error but already swinging toward it at the full rate: ease the rudder.
    assert!(surface.rudder_deg[60][30] < surface.rudder_deg[60][15]);
}
