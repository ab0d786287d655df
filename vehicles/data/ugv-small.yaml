# A small four-wheeled skid-steer ground robot (about 40 kg).
name: ugv-small
description: "Small four-wheeled skid-steer UGV, 0.15 m wheels, about 40 kg"
drive: skid_steer
body: {length_m: 0.6, width_m: 0.45, height_m: 0.3, mass_kg: 36, ground_clearance_m: 0.08}
wheels: {count: 4, radius_m: 0.15, width_m: 0.08, mass_kg: 1.0, friction: 1.0}
motors: {max_torque_nm: 12, max_speed_rad_s: 12}
limits: {max_step_m: 0.12, max_slope_deg: 25, clearance_m: 0.4}
