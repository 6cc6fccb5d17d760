#include "airsusp/io/margins_report.hpp"

#include <fmt/format.h>

#include <cmath>

namespace airsusp::io {

namespace {

using nlohmann::ordered_json;

ordered_json optional_number(const std::optional<double>& v) {
  return v ? ordered_json(*v) : ordered_json(nullptr);
}

ordered_json matrix_json(const Eigen::MatrixXd& m) {
  ordered_json rows = ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    ordered_json row = ordered_json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

ordered_json vector_json(const Eigen::VectorXd& v) {
  ordered_json out = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

ordered_json row_json(const Eigen::RowVectorXd& v) {
  ordered_json out = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

ordered_json margins_of(const analysis::LoopMargins& m) {
  ordered_json j;
  j["stable"] = m.stable;
  j["spectral_radius"] = m.spectral_radius;
  j["gain_margin_up_dB"] = optional_number(m.gain_margin_up_dB);
  j["gain_margin_up_Hz"] = optional_number(m.gain_margin_up_Hz);
  j["gain_margin_down_dB"] = optional_number(m.gain_margin_down_dB);
  j["gain_margin_down_Hz"] = optional_number(m.gain_margin_down_Hz);
  j["phase_margin_deg"] = optional_number(m.phase_margin_deg);
  j["phase_margin_Hz"] = optional_number(m.phase_margin_Hz);
  j["delay_margin_ms"] =
      m.delay_margin_s ? ordered_json(*m.delay_margin_s * 1e3) : ordered_json(nullptr);
  j["delay_margin_Hz"] = optional_number(m.delay_margin_Hz);
  j["disk_margin"] = m.disk_margin;
  j["disk_gain_margin_dB"] = optional_number(m.disk_gain_margin_dB);
  j["disk_phase_margin_deg"] = m.disk_phase_margin_deg;
  j["disk_margin_Hz"] = m.disk_margin_Hz;
  j["gain_crossovers_Hz"] = m.gain_crossovers_Hz;
  j["phase_crossovers_Hz"] = m.phase_crossovers_Hz;
  ordered_json poles = ordered_json::array();
  for (const auto& p : m.poles) {
    poles.push_back({{"frequency_Hz", p.frequency_Hz},
                     {"damping", p.damping},
                     {"s_real_1_s", p.s.real()},
                     {"s_imag_rad_s", p.s.imag()},
                     {"z_real", p.z.real()},
                     {"z_imag", p.z.imag()}});
  }
  j["poles"] = poles;
  j["poles_at_origin"] = m.poles_at_origin;
  return j;
}

ordered_json loop_of(const analysis::LinearLoop& l) {
  ordered_json j;
  j["sample_period_s"] = l.sample_period_s;
  j["delay_samples"] = l.delay_samples;
  j["plant_states"] = l.plant_states;
  j["plant_a"] = matrix_json(l.plant_a);
  j["plant_b"] = vector_json(l.plant_b);
  j["plant_ad"] = matrix_json(l.plant_ad);
  j["plant_bd"] = vector_json(l.plant_bd);
  j["plant_flow_gain_kg_sV"] = l.plant_flow_gain_kg_sV;
  j["controller_states"] = l.controller_states;
  j["controller_a"] = matrix_json(l.controller_a);
  j["controller_b"] = matrix_json(l.controller_b);
  j["controller_c"] = row_json(l.controller_c);
  j["controller_d"] = row_json(l.controller_d);
  j["controller_inversion_V_kg_s"] = l.controller_inversion_V_kg_s;
  j["open_a"] = matrix_json(l.open_a);
  j["open_b"] = vector_json(l.open_b);
  j["open_c"] = row_json(l.open_c);
  return j;
}

std::string db_text(const std::optional<double>& db, const std::optional<double>& hz) {
  if (!db) return "none";
  return fmt::format("{:.1f} dB at {:.1f} Hz", *db, *hz);
}

}  // namespace

ordered_json margins_json(const Scenario& scenario, const analysis::MarginsReport& r) {
  const control::DesignModel design = sim::design_model_of(scenario.setup);
  ordered_json j;
  j["scenario"] = scenario.name;
  j["controller"] = r.controller;
  j["design_fingerprint"] = r.design_fingerprint;
  j["plant_sprung_mass_kg"] = scenario.setup.active.car.sprung_mass_kg;
  j["design_sprung_mass_kg"] = design.plant.car.sprung_mass_kg;
  j["plant_max_area_m2"] = scenario.setup.active.valve.max_area_m2;
  j["design_max_area_m2"] = design.plant.valve.max_area_m2;
  j["design_ecu_rate_Hz"] = design.sample_rate_Hz;
  j["design_delay_samples"] = design.delay_samples;
  j["design_spool_natural_frequency_Hz"] =
      design.spool ? ordered_json(design.spool->natural_frequency_Hz) : ordered_json(nullptr);
  j["design_spool_damping_ratio"] =
      design.spool ? ordered_json(design.spool->damping_ratio) : ordered_json(nullptr);
  j["notes"] = margins_notes(scenario);
  j["ecu_rate_Hz"] = scenario.setup.ecu.sample_rate_Hz;
  j["delay_samples"] = scenario.setup.ecu.delay_samples;
  j["spool_natural_frequency_Hz"] =
      scenario.setup.spool_dynamics ? ordered_json(scenario.setup.valve_drive.natural_frequency_Hz)
                                    : ordered_json(nullptr);
  j["spool_damping_ratio"] = scenario.setup.spool_dynamics
                                 ? ordered_json(scenario.setup.valve_drive.damping_ratio)
                                 : ordered_json(nullptr);
  j["worst"] = margins_of(r.worst);
  j["charging"] = margins_of(r.charging);
  j["venting"] = margins_of(r.venting);
  j["loops"] = {{"charging", loop_of(r.charging_loop)}, {"venting", loop_of(r.venting_loop)}};
  return j;
}

std::vector<std::string> margins_notes(const Scenario& scenario) {
  const sim::RunSetup& s = scenario.setup;
  std::vector<std::string> notes;
  if (s.valve_drive.dead_band_V > 0.0) {
    notes.push_back(fmt::format(
        "the valve drive's dead band of {:.3g} V is taken as its slope beyond it (1): inside it "
        "small commands do not reach the valve, which no linearisation shows",
        s.valve_drive.dead_band_V));
  }
  if (s.ecu.noise_position_m > 0.0 || s.ecu.noise_velocity_m_s > 0.0 ||
      s.ecu.noise_pressure_Pa > 0.0) {
    notes.emplace_back("sensor noise does not enter the linearisation");
  }
  const control::DesignModel design = sim::design_model_of(s);
  if (design.sample_rate_Hz != s.ecu.sample_rate_Hz) {
    notes.push_back(
        fmt::format("the controller is designed for {:.4g} Hz and runs at the ECU's {:.4g} Hz (set "
                    "design.ecu.sample_rate_Hz too to design it for that rate)",
                    design.sample_rate_Hz, s.ecu.sample_rate_Hz));
  }
  return notes;
}

std::string margins_text(const Scenario& scenario, const analysis::MarginsReport& r) {
  const sim::RunSetup& s = scenario.setup;
  const control::DesignModel design = sim::design_model_of(s);
  std::string out;
  out += fmt::format("{}: the {} controller (design {}) on the plant linearised at rest\n",
                     scenario.name, r.controller,
                     r.design_fingerprint.empty() ? "-" : r.design_fingerprint);
  auto spool = [](const std::optional<physics::SpoolParams>& sp) {
    return sp ? fmt::format("spool {:.4g} Hz, damping {:.3g}", sp->natural_frequency_Hz,
                            sp->damping_ratio)
              : std::string("no spool lag");
  };
  const std::optional<physics::SpoolParams> plant_spool =
      s.spool_dynamics && s.ecu.sampled ? std::optional(s.valve_drive) : std::nullopt;
  out += fmt::format(
      "  plant:  body {:.4g} kg, valve {:.4g} m^2, ECU {:.4g} Hz with {} sample{} of delay, "
      "{}\n",
      s.active.car.sprung_mass_kg, s.active.valve.max_area_m2, s.ecu.sample_rate_Hz,
      s.ecu.delay_samples, s.ecu.delay_samples == 1 ? "" : "s", spool(plant_spool));
  out += fmt::format(
      "  design: body {:.4g} kg, valve {:.4g} m^2, ECU {:.4g} Hz with {} sample{} of delay, "
      "{}\n",
      design.plant.car.sprung_mass_kg, design.plant.valve.max_area_m2, design.sample_rate_Hz,
      design.delay_samples, design.delay_samples == 1 ? "" : "s", spool(design.spool));
  out += "  loop broken at the valve command; both sides of the valve (charging, venting)\n";
  for (const std::string& note : margins_notes(scenario)) out += "  note: " + note + "\n";
  out += "\n";
  out += fmt::format("| {:<22} | {:<24} | {:<24} |\n", "", "charging", "venting");
  out += fmt::format("|{:-<24}|{:-<26}|{:-<26}|\n", "", "", "");
  auto row = [&](const std::string& name, const std::string& c, const std::string& v) {
    out += fmt::format("| {:<22} | {:<24} | {:<24} |\n", name, c, v);
  };
  const auto& c = r.charging;
  const auto& v = r.venting;
  row("closed loop", c.stable ? "stable" : "UNSTABLE", v.stable ? "stable" : "UNSTABLE");
  // An unstable loop has no margin: its rows say so rather than "none" (unbounded).
  const auto or_unstable = [](const analysis::LoopMargins& m, std::string text) {
    return m.stable ? text : std::string("– (unstable)");
  };
  row("gain margin up", or_unstable(c, db_text(c.gain_margin_up_dB, c.gain_margin_up_Hz)),
      or_unstable(v, db_text(v.gain_margin_up_dB, v.gain_margin_up_Hz)));
  row("gain margin down", or_unstable(c, db_text(c.gain_margin_down_dB, c.gain_margin_down_Hz)),
      or_unstable(v, db_text(v.gain_margin_down_dB, v.gain_margin_down_Hz)));
  auto phase = [](const analysis::LoopMargins& m) {
    return m.phase_margin_deg
               ? fmt::format("{:.1f}° at {:.1f} Hz", *m.phase_margin_deg, *m.phase_margin_Hz)
               : std::string("none");
  };
  row("phase margin", or_unstable(c, phase(c)), or_unstable(v, phase(v)));
  auto delay = [](const analysis::LoopMargins& m) {
    return m.delay_margin_s
               ? fmt::format("{:.2f} ms at {:.1f} Hz", *m.delay_margin_s * 1e3, *m.delay_margin_Hz)
               : std::string("none");
  };
  row("delay margin", or_unstable(c, delay(c)), or_unstable(v, delay(v)));
  auto disk = [](const analysis::LoopMargins& m) {
    return fmt::format("{:.3f}: {} {:.1f}°", m.disk_margin,
                       m.disk_gain_margin_dB ? fmt::format("±{:.1f} dB", *m.disk_gain_margin_dB)
                                             : std::string("any gain"),
                       m.disk_phase_margin_deg);
  };
  row("disk margin", disk(c), disk(v));

  const analysis::LoopMargins& w = r.worst;
  if (!w.stable) {
    out += fmt::format(
        "\nworst of both: the closed loop is UNSTABLE (spectral radius {:.4f}): no margin; the "
        "poles with negative damping below grow\n",
        w.spectral_radius);
  } else {
    out += fmt::format(
        "\nworst of both: gain {} up, {} down; phase {}; delay {}; disk {}\n",
        w.gain_margin_up_dB ? fmt::format("{:.1f} dB", *w.gain_margin_up_dB) : "unbounded",
        w.gain_margin_down_dB ? fmt::format("{:.1f} dB", *w.gain_margin_down_dB) : "unbounded",
        w.phase_margin_deg ? fmt::format("{:.1f}°", *w.phase_margin_deg) : "none",
        w.delay_margin_s ? fmt::format("{:.2f} ms", *w.delay_margin_s * 1e3) : "none",
        fmt::format("{:.3f}", w.disk_margin));
  }
  const analysis::LoopMargins& p = c.spectral_radius >= v.spectral_radius ? c : v;
  out += fmt::format("\nclosed-loop poles ({} side), s-plane equivalents:\n", to_string(p.side));
  out += "| frequency [Hz] | damping | s [1/s] |\n|---|---|---|\n";
  for (const auto& pole : p.poles) {
    out += fmt::format("| {:.3f} | {:.3f} | {:.4g} {} {:.4g}i |\n", pole.frequency_Hz, pole.damping,
                       pole.s.real(), pole.s.imag() < 0 ? "-" : "+", std::fabs(pole.s.imag()));
  }
  if (p.poles_at_origin > 0) {
    out += fmt::format("and {} pole{} at z = 0 (delay line, dead-beat modes)\n", p.poles_at_origin,
                       p.poles_at_origin == 1 ? "" : "s");
  }
  return out;
}

}  // namespace airsusp::io
