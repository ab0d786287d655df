#include "groundstar/experiment/json.hpp"

namespace groundstar::experiment {

nlohmann::json climb_to_json(const sim::ClimbVerdict& c) {
  return {{"at_m", c.at_m},
          {"planned_height_m", c.planned_height_m},
          {"outcome", std::string(sim::to_string(c.outcome))},
          {"time_s", c.time_s},
          {"achieved_height_m", c.achieved_height_m},
          {"peak_torque_nm", c.peak_torque_nm},
          {"max_slip", c.max_slip}};
}

nlohmann::json drop_to_json(const sim::DropVerdict& d) {
  return {{"at_m", d.at_m},
          {"planned_height_m", d.planned_height_m},
          {"outcome", std::string(sim::to_string(d.outcome))},
          {"time_s", d.time_s},
          {"achieved_m", d.achieved_m},
          {"max_tilt_deg", d.max_tilt_deg},
          {"peak_fall_speed_m_s", d.peak_fall_speed_m_s}};
}

nlohmann::json report_to_json(const sim::MissionReport& r, const JsonOptions& options) {
  nlohmann::json climbs = nlohmann::json::array();
  for (const auto& c : r.climbs) climbs.push_back(climb_to_json(c));
  nlohmann::json drops = nlohmann::json::array();
  for (const auto& d : r.drops) drops.push_back(drop_to_json(d));
  const auto& p = r.final_position_m;
  nlohmann::json j = {{"outcome", std::string(sim::to_string(r.outcome))},
                      {"reason", r.reason},
                      {"sim_time_s", r.sim_time_s},
                      {"wall_time_s", r.wall_time_s},
                      {"real_time_factor", r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0},
                      {"steps", r.steps},
                      {"path_length_m", r.path_length_m},
                      {"effective_track_m", r.effective_track_m},
                      {"progress_m", r.progress_m},
                      {"distance_m", r.distance_m},
                      {"cross_track_rms_m", r.cross_track_rms_m},
                      {"cross_track_max_m", r.cross_track_max_m},
                      {"max_roll_deg", r.max_roll_deg},
                      {"max_pitch_deg", r.max_pitch_deg},
                      {"time_at_torque_cap_s", r.time_at_torque_cap_s},
                      {"chassis_strikes", r.chassis_strikes},
                      {"final_position_m", {p.x(), p.y(), p.z()}},
                      {"climbs", climbs},
                      {"drops", drops}};
  if (!options.timing) {
    j.erase("wall_time_s");
    j.erase("real_time_factor");
  }
  return j;
}

}  // namespace groundstar::experiment
