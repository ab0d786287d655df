# A large four-wheeled skid-steer ground robot (about 212 kg: 164 kg body + 4 x 12 kg wheels).
# Its 0.35 m wheels climb steps that stop ugv-small.
name: ugv-large
description: "Large four-wheeled skid-steer UGV, 0.35 m wheels, about 210 kg"
drive: skid_steer
body: {length_m: 1.3, width_m: 0.8, height_m: 0.5, mass_kg: 164, ground_clearance_m: 0.25}
wheels: {count: 4, radius_m: 0.35, width_m: 0.2, mass_kg: 12, friction: 1.0, rolling_friction: 0.01,
         wheelbase_m: 0.8}    # shorter than the track (1.0 m) so it can skid-turn
suspension: {damping_ratio: 0.7, travel_m: 0.06}   # stiffness derived: sag = travel / 3
motors: {max_torque_nm: 220, max_speed_rad_s: 6}    # per wheel; 2.1 m/s top speed
# From `groundstar calibrate --vehicle ugv-large`: 0.167 m steps at 0.21 m/s, 37.0 deg ramps;
# 95 % of that, rounded down.
limits: {max_step_m: 0.158, max_slope_deg: 35.0, clearance_m: 0.8}
