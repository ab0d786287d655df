# A small four-wheeled skid-steer ground robot (about 40 kg: 30 kg body + 4 x 2.5 kg wheels;
# wheels that heavy are real, and they keep the wheel-to-chassis mass ratio kind to the solver).
name: ugv-small
description: "Small four-wheeled skid-steer UGV, 0.15 m wheels, about 40 kg"
drive: skid_steer
body: {length_m: 0.6, width_m: 0.45, height_m: 0.3, mass_kg: 30, ground_clearance_m: 0.08}
wheels: {count: 4, radius_m: 0.15, width_m: 0.08, mass_kg: 2.5, friction: 1.0, rolling_friction: 0.01,
         wheelbase_m: 0.42}   # shorter than the track (0.53 m) so it can skid-turn
suspension: {damping_ratio: 0.7, travel_m: 0.03}   # stiffness derived: sag = travel / 3
motors: {max_torque_nm: 20, max_speed_rad_s: 12}    # per wheel; 1.8 m/s top speed
# From `groundstar calibrate --vehicle ugv-small`: it physically climbs 0.089 m steps at its
# slowest approach (0.18 m/s) and 37.0 deg ramps; 95 % of that, rounded down.
limits: {max_step_m: 0.084, max_slope_deg: 35.0, clearance_m: 0.4}
