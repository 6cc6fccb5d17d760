#include "schema.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "airsusp/control/controller_registry.hpp"
#include "airsusp/io/number_text.hpp"
#include "airsusp/io/scenario_file.hpp"
#include "body_force.hpp"
#include "design.hpp"
#include "road.hpp"

namespace airsusp::io::scenario_detail {

using sim::RunStatus;
using sim::SuspensionSystem;

std::string range_text(const Range& r, const std::string& unit) {
  if (std::isinf(r.lo) && std::isinf(r.hi))
    return unit.empty() ? "any value" : "any value, " + unit;
  std::string text = fmt::format("{}{}, {}{}", r.lo_open ? "(" : "[", number_text(r.lo),
                                 number_text(r.hi), r.hi_open ? ")" : "]");
  if (!unit.empty()) text += " " + unit;
  return text;
}

namespace {

const std::vector<std::string>& statuses() {
  static const std::vector<std::string> list = {"ok", "actuator_limit", "non_physical_state",
                                                "solver_failure"};
  return list;
}

RunStatus status_from(const std::string& s) {
  if (s == "actuator_limit") return RunStatus::kActuatorLimit;
  if (s == "non_physical_state") return RunStatus::kNonPhysicalState;
  if (s == "solver_failure") return RunStatus::kSolverFailure;
  return RunStatus::kOk;
}

}  // namespace

Section<Scenario> scenario_schema() {
  using S = Scenario;
  Section<S> root;
  root.fields.push_back(choice<S>(
      "preset",
      "defaults the other keys start from: thesis (SPEC, continuous law, unbounded command) or "
      "realistic (+-5 V, 60 Hz spool, 1 kHz ECU, tabulated spring, bump stops, LQR)",
      {"thesis", "realistic"}, [](const S& s) { return s.preset; },
      [](S& s, const std::string& v) { s.preset = v; }));
  root.fields.push_back(text<S>("name", "names the outputs: letters, digits, _ . -",
                                [](S& s) -> std::string& { return s.name; }));
  root.fields.push_back(text<S>("description", "one line for tables; empty: said of the road",
                                [](S& s) -> std::string& { return s.description; }));
  root.fields.push_back(choice<S>(
      "systems", "which suspensions run", {"both", "active", "passive"},
      [](const S& s) {
        if (s.systems.size() == 2) return std::string("both");
        return std::string(sim::to_string(s.systems.front()));
      },
      [](S& s, const std::string& v) {
        if (v == "both") s.systems = {SuspensionSystem::kActive, SuspensionSystem::kPassive};
        if (v == "active") s.systems = {SuspensionSystem::kActive};
        if (v == "passive") s.systems = {SuspensionSystem::kPassive};
      }));
  root.fields.push_back(number<S>("duration_s", "s", "simulated time", open_closed(0, 1e6),
                                  [](S& s) -> double& { return s.setup.duration_s; }));

  Section<S> expected{"expected_status", "the end each run is expected to reach", {}, {}};
  for (auto system : {SuspensionSystem::kActive, SuspensionSystem::kPassive}) {
    expected.fields.push_back(choice<S>(
        sim::to_string(system), std::string("of the ") + sim::to_string(system) + " run",
        statuses(),
        [system](const S& s) { return std::string(sim::to_string(s.expected_status(system))); },
        [system](S& s, const std::string& v) { s.expected[system] = status_from(v); }));
  }

  Section<S> vehicle{"vehicle", "quarter car (Table A.1); shared by both systems", {}, {}};
  vehicle.fields = {
      number<S>("sprung_mass_kg", "kg", "Mb, body mass on this corner", positive(),
                [](S& s) -> double& { return s.setup.active.car.sprung_mass_kg; }),
      number<S>("unsprung_mass_kg", "kg", "Mus, wheel, brake and part of the suspension",
                positive(), [](S& s) -> double& { return s.setup.active.car.unsprung_mass_kg; }),
      number<S>("damping_N_s_m", "N s/m", "Ca, damper of both systems", non_negative(),
                [](S& s) -> double& { return s.setup.active.car.damping_N_s_m; }),
      number<S>("tyre_stiffness_N_m", "N/m", "Kt", positive(),
                [](S& s) -> double& { return s.setup.active.car.tyre_stiffness_N_m; }),
      number<S>("gravity_m_s2", "m/s^2", "g; sets the static pressure", open_closed(0, 100),
                [](S& s) -> double& { return s.setup.active.car.gravity_m_s2; }),
      number<S>("track_width_m", "m", "T_track of the roll angle atan(2 x1 / T) [5.1]", positive(),
                [](S& s) -> double& { return s.setup.track_width_m; }),
      number<S>("stroke_extension_m", "m", "available travel in extension (metrics)", positive(),
                [](S& s) -> double& { return s.stroke_extension_m; }),
      number<S>("stroke_compression_m", "m", "available travel in compression (metrics)",
                positive(), [](S& s) -> double& { return s.stroke_compression_m; }),
  };

  Section<S> spring{
      "air_spring",
      "the air spring: constant effective area (thesis 3.3) or a characteristic over travel",
      {},
      {}};
  spring.fields = {
      number<S>("effective_area_m2", "m^2", "A_eff", positive(),
                [](S& s) -> double& { return s.setup.active.spring.effective_area_m2; }),
      number<S>("static_volume_m3", "m^3", "V0 at the static height; V = V0 + A zeta", positive(),
                [](S& s) -> double& { return s.setup.active.spring.static_volume_m3; }),
      number<S>("stiffness_N_m", "N/m", "Ka, elastic stiffness beside A (P - P0)", non_negative(),
                [](S& s) -> double& { return s.setup.active.spring.stiffness_N_m; }),
      number<S>(
          "min_pressure_bar", "bar", "lower end of the working range, absolute", positive(),
          [](S& s) -> double& { return s.setup.active.spring.min_pressure_Pa; }, 1e5),
      number<S>(
          "max_pressure_bar", "bar", "upper end of the working range, absolute", positive(),
          [](S& s) -> double& { return s.setup.active.spring.max_pressure_Pa; }, 1e5),
      choice<S>(
          "characteristic",
          "constant: A and V = V0 + A zeta (thesis); double_convoluted: an illustrative "
          "datasheet-like table scaled to A and V0; table: the CSV of table_file",
          {"constant", "double_convoluted", "table"},
          [](const S& s) { return s.spring_characteristic; },
          [](S& s, const std::string& v) { s.spring_characteristic = v; }),
      text<S>("table_file", "CSV with columns travel_m, effective_area_m2, volume_m3",
              [](S& s) -> std::string& { return s.spring_table_file; }),
      number<S>("table_stroke_m", "m", "half-range of travel of the double_convoluted table",
                positive(), [](S& s) -> double& { return s.spring_table_stroke_m; }),
  };

  Section<S> stops{"bump_stops", "rubber stops at the stroke ends (both systems)", {}, {}};
  stops.fields = {
      flag<S>("enabled", "fit bump stops (the thesis has none)",
              [](S& s) -> bool& { return s.bump_stops_enabled; }),
      number<S>("extension_clearance_m", "m", "free travel in extension", non_negative(),
                [](S& s) -> double& { return s.bump_stops.extension_clearance_m; }),
      number<S>("compression_clearance_m", "m", "free travel in compression", non_negative(),
                [](S& s) -> double& { return s.bump_stops.compression_clearance_m; }),
      number<S>("stiffness_N_m", "N/m", "k of F = k d + k3 d^3", non_negative(),
                [](S& s) -> double& { return s.bump_stops.stiffness_N_m; }),
      number<S>("progressive_N_m3", "N/m^3", "k3 of F = k d + k3 d^3", non_negative(),
                [](S& s) -> double& { return s.bump_stops.progressive_N_m3; }),
      number<S>("damping_N_s_m", "N s/m", "damping while in contact", non_negative(),
                [](S& s) -> double& { return s.bump_stops.damping_N_s_m; }),
  };

  Section<S> supply{"supply",
                    "what feeds the valve: the thesis' infinite supply at "
                    "valve.supply_pressure_bar, or a finite reservoir with a compressor",
                    {},
                    {}};
  supply.fields = {
      flag<S>("reservoir", "a finite reservoir refilled by a compressor (active system)",
              [](S& s) -> bool& { return s.reservoir_enabled; }),
      number<S>("volume_m3", "m^3", "reservoir volume V_r", positive(),
                [](S& s) -> double& { return s.reservoir.volume_m3; }),
      number<S>(
          "initial_pressure_bar", "bar", "reservoir pressure at t = 0, absolute", positive(),
          [](S& s) -> double& { return s.reservoir.initial_pressure_Pa; }, 1e5),
      number<S>(
          "compressor_flow_g_s", "g/s", "compressor mass flow while it runs", non_negative(),
          [](S& s) -> double& { return s.reservoir.compressor_flow_kg_s; }, 1e-3),
      number<S>(
          "cut_in_bar", "bar", "the compressor starts at or below this pressure, absolute",
          positive(), [](S& s) -> double& { return s.reservoir.cut_in_Pa; }, 1e5),
      number<S>(
          "cut_out_bar", "bar", "it stops at or above this pressure (> cut_in_bar), absolute",
          positive(), [](S& s) -> double& { return s.reservoir.cut_out_Pa; }, 1e5),
  };

  Section<S> gas{"gas", "air as an ideal gas", {}, {}};
  gas.fields = {
      number<S>("polytropic_exponent", "", "k", open_closed(1, 2),
                [](S& s) -> double& { return s.setup.active.gas.polytropic_exponent; }),
      number<S>("gas_constant_J_kgK", "J/(kg K)", "R", positive(),
                [](S& s) -> double& { return s.setup.active.gas.gas_constant_J_kgK; }),
      number<S>("temperature_K", "K", "T", positive(),
                [](S& s) -> double& { return s.setup.active.gas.temperature_K; }),
      number<S>(
          "atmospheric_pressure_bar", "bar", "Patm, absolute", positive(),
          [](S& s) -> double& { return s.setup.active.gas.atmospheric_pressure_Pa; }, 1e5),
  };

  Section<S> valve{"valve", "3/3 proportional valve (thesis 3.4)", {}, {}};
  valve.fields = {
      number<S>("max_area_m2", "m^2", "Amax, orifice area at full command", positive(),
                [](S& s) -> double& { return s.setup.active.valve.max_area_m2; }),
      number<S>("max_command_V", "V", "umax, the command of full opening", positive(),
                [](S& s) -> double& { return s.setup.active.valve.max_command_V; }),
      number<S>(
          "supply_pressure_bar", "bar", "Ps, absolute; must exceed Patm", positive(),
          [](S& s) -> double& { return s.setup.active.valve.supply_pressure_Pa; }, 1e5),
      choice<S>(
          "flow_model",
          "orifice: the thesis' [3.13-3.16]; iso6358: sonic conductance C, critical ratio b and "
          "a laminar region near sigma = 1",
          {"orifice", "iso6358"},
          [](const S& s) {
            return std::string(s.setup.active.valve.iso6358 ? "iso6358" : "orifice");
          },
          [](S& s, const std::string& v) { s.setup.active.valve.iso6358 = v == "iso6358"; }),
      number<S>(
          "sonic_conductance_dm3_s_bar", "dm^3/(s bar)",
          "ISO 6358 C at full opening; 0: the C whose choked flow equals the orifice's",
          non_negative(),
          [](S& s) -> double& { return s.setup.active.valve.iso.sonic_conductance_m3_sPa; }, 1e-8),
      number<S>("critical_ratio", "", "ISO 6358 b", open(0, 1),
                [](S& s) -> double& { return s.setup.active.valve.iso.critical_ratio; }),
      flag<S>("saturate", "limit the command to +-max_command_V (the thesis does not)",
              [](S& s) -> bool& { return s.setup.valve_drive.saturate; }),
      number<S>("dead_band_V", "V", "commands below this do not open the valve", non_negative(),
                [](S& s) -> double& { return s.setup.valve_drive.dead_band_V; }),
      flag<S>("spool_dynamics", "second-order spool lag (needs ecu.sampled)",
              [](S& s) -> bool& { return s.setup.spool_dynamics; }),
      number<S>("spool_natural_frequency_Hz", "Hz", "natural frequency of the spool lag",
                positive(),
                [](S& s) -> double& { return s.setup.valve_drive.natural_frequency_Hz; }),
      number<S>("spool_damping_ratio", "", "damping ratio of the spool lag", positive(),
                [](S& s) -> double& { return s.setup.valve_drive.damping_ratio; }),
  };

  Section<S> controller{"controller", "backstepping law (chapter 4, Table B.1), SI", {}, {}};
  controller.fields = {
      choice<S>(
          "type",
          "control law; all but the thesis backstepping need ecu.sampled (see docs/controllers.md)",
          control::controller_type_names(), [](const S& s) { return s.setup.controller.type; },
          [](S& s, const std::string& v) { s.setup.controller.type = v; }),
      number<S>("c1_1_s", "1/s", "c1", positive(),
                [](S& s) -> double& { return s.setup.gains.c1_1_s; }),
      number<S>("c2_1_s", "1/s", "c2", positive(),
                [](S& s) -> double& { return s.setup.gains.c2_1_s; }),
      number<S>("c3_1_s", "1/s", "c3", positive(),
                [](S& s) -> double& { return s.setup.gains.c3_1_s; }),
      number<S>("b3_m2_s_Pa2", "m^2 s/Pa^2",
                "b3 of b3 h3^2 e3; Table B.1's 0.01 is for bar, 1e-12 in Pa", non_negative(),
                [](S& s) -> double& { return s.setup.gains.b3; }),
      number<S>("epsilon0_1_s", "1/s", "filter rate inside the comfort band", positive(),
                [](S& s) -> double& { return s.setup.gains.epsilon0_1_s; }),
      number<S>("kappa1_1_s", "1/s", "gain of phi_m on the filter rate", non_negative(),
                [](S& s) -> double& { return s.setup.gains.kappa1_1_s; }),
      number<S>("inversion_limit_V", "V",
                "|u| at which the valve inversion is singular: ends the run as actuator_limit",
                positive(), [](S& s) -> double& { return s.setup.inversion_limit_V; }),
      number<S>("levelling_time_s", "s",
                fmt::format("levelling time: the sampled laws ({}) learn the static pressure "
                            "by integrating the travel; inf: the first measurement",
                            fmt::join(control::levelling_controller_names(), ", ")),
                open_closed(0, kInf),
                [](S& s) -> double& { return s.setup.controller.levelling_time_s; }),
  };

  // Each controller's own section, as its registry entry describes it.
  for (const control::ControllerEntry& entry : control::controller_entries()) {
    if (entry.parameters.empty()) continue;
    Section<S> own{entry.name, entry.description, {}, {}};
    for (const control::ControllerParameter& p : entry.parameters) {
      Field<S> f = field_of<S>(p.key, Kind::kNumber, p.description, p.unit);
      f.range = Range{p.range.lo, p.range.hi, p.range.lo_open, p.range.hi_open};
      f.get_number = [get = p.get, name = entry.name](const S& s) {
        return get(s.setup.controller.params_of(name));
      };
      f.set_number = [set = p.set, name = entry.name](S& s, double v) {
        set(s.setup.controller.params_of(name), v);
      };
      own.fields.push_back(std::move(f));
    }
    controller.children.push_back(std::move(own));
  }

  auto band = [](std::string key, bool rough) {
    Section<S> b{std::move(key), rough ? "comfort band on rough roads" : "on smooth roads", {}, {}};
    b.fields = {
        number<S>("m1_m", "m", "half-width of the band", non_negative(),
                  [rough](S& s) -> double& {
                    return rough ? s.setup.adaptation.rough.m1_m : s.setup.adaptation.smooth.m1_m;
                  }),
        number<S>("m2_m", "m", "travel beyond m1 where phi_m = 1", positive(),
                  [rough](S& s) -> double& {
                    return rough ? s.setup.adaptation.rough.m2_m : s.setup.adaptation.smooth.m2_m;
                  }),
    };
    return b;
  };
  Section<S> adaptation{"road_adaptation", "five-state road adaptation (4.2.2)", {}, {}};
  adaptation.fields = {
      flag<S>("enabled", "adapt the band to the road",
              [](S& s) -> bool& { return s.setup.adaptation.enabled; }),
      number<S>("smooth_to_rough_travel_m", "m", "t_SR", positive(),
                [](S& s) -> double& { return s.setup.adaptation.smooth_to_rough_travel_m; }),
      number<S>("rough_to_smooth_travel_m", "m", "t_RS", positive(),
                [](S& s) -> double& { return s.setup.adaptation.rough_to_smooth_travel_m; }),
      number<S>("dwell_s", "s", "T_dwell below t_RS before smooth again", non_negative(),
                [](S& s) -> double& { return s.setup.adaptation.dwell_s; }),
  };
  adaptation.children = {band("smooth", false), band("rough", true)};

  Section<S> ecu{
      "ecu", "the controller in discrete time (false: continuous, as the thesis)", {}, {}};
  ecu.fields = {
      flag<S>("sampled", "run the law at sample_rate_Hz with a zero-order hold",
              [](S& s) -> bool& { return s.setup.ecu.sampled; }),
      number<S>("sample_rate_Hz", "Hz", "ECU rate", closed(10, 1e6),
                [](S& s) -> double& { return s.setup.ecu.sample_rate_Hz; }),
      integer<S>("delay_samples", "", "measurement delay in samples", closed(0, 1000),
                 [](S& s) -> int& { return s.setup.ecu.delay_samples; }),
      number<S>("noise_position_m", "m", "sensor noise (standard deviation) on x1, x3",
                non_negative(), [](S& s) -> double& { return s.setup.ecu.noise_position_m; }),
      number<S>("noise_velocity_m_s", "m/s", "sensor noise on x2, x4", non_negative(),
                [](S& s) -> double& { return s.setup.ecu.noise_velocity_m_s; }),
      number<S>(
          "noise_pressure_bar", "bar", "sensor noise on P", non_negative(),
          [](S& s) -> double& { return s.setup.ecu.noise_pressure_Pa; }, 1e5),
      integer<S>("noise_seed", "", "same seed, same noise", closed(0, 9007199254740992.0),
                 [](S& s) -> std::uint64_t& { return s.setup.ecu.noise_seed; }),
  };

  Section<S> passive{"passive", "the passive reference (2.1, 2.2)", {}, {}};
  passive.fields = {
      number<S>("spring_stiffness_N_m", "N/m", "K_pas; damper and masses from vehicle", positive(),
                [](S& s) -> double& { return s.setup.passive.spring_stiffness_N_m; }),
  };

  std::vector<std::string> methods = {"auto"};
  for (sim::IntegrationMethod m : sim::kIntegrationMethods) methods.emplace_back(sim::to_string(m));
  Section<S> solver{"solver", "the integrator and the run's budget", {}, {}};
  solver.fields = {
      choice<S>(
          "method",
          "integration method (docs/model.md, Speed); auto: arkode_erk for the sampled loop, "
          "cvode_bdf for the continuous law and the passive car",
          methods,
          [](const S& s) {
            return s.setup.solver.method ? std::string(sim::to_string(*s.setup.solver.method))
                                         : std::string("auto");
          },
          [](S& s, const std::string& v) {
            s.setup.solver.method = v == "auto" ? std::nullopt : sim::parse_integration_method(v);
          }),
      // Upper bounds where the error control still controls: beyond them a step may carry the
      // car kilometres and the run still end "ok".
      number<S>("rel_tol", "", "relative tolerance", open_closed(0, 1e-2),
                [](S& s) -> double& { return s.setup.solver.rel_tol; }),
      number<S>("abs_tol_position_m", "m", "absolute tolerance on positions",
                open_closed(0, 1e-3),
                [](S& s) -> double& { return s.setup.solver.abs_tol_position_m; }),
      number<S>("abs_tol_velocity_m_s", "m/s", "absolute tolerance on velocities",
                open_closed(0, 1e-2),
                [](S& s) -> double& { return s.setup.solver.abs_tol_velocity_m_s; }),
      number<S>("abs_tol_pressure_Pa", "Pa", "absolute tolerance on the pressure",
                open_closed(0, 1e3),
                [](S& s) -> double& { return s.setup.solver.abs_tol_pressure_Pa; }),
      integer<S>("max_order", "", "BDF order limit of cvode_bdf", closed(1, 5),
                 [](S& s) -> int& { return s.setup.solver.max_order; }),
      integer<S>("max_steps", "", "step budget of the run", closed(1, 1e12),
                 [](S& s) -> long& { return s.setup.solver.max_steps; }),
      number<S>("max_wall_time_s", "s", "wall-time budget of the run", positive(),
                [](S& s) -> double& { return s.setup.solver.max_wall_time_s; }),
      flag<S>("analytic_jacobian",
              "hand-derived Jacobian where the system has one (passive, sampled active); "
              "false: CVODE's difference quotients",
              [](S& s) -> bool& { return s.setup.solver.analytic_jacobian; }),
      number<S>("min_volume_fraction", "", "V / V0 below which the spring has collapsed",
                open(0, 1), [](S& s) -> double& { return s.setup.min_volume_fraction; }),
  };

  Section<S> output{"output", "what is written", {}, {}};
  output.fields = {
      number<S>("sample_rate_Hz", "Hz", "rate of the output grid", closed(250, 1e6),
                [](S& s) -> double& { return s.setup.sample_rate_Hz; }),
      flag<S>("figures", "draw the run's figures (SVG, gnuplot)",
              [](S& s) -> bool& { return s.figures; }),
      number<S>("max_trace_MiB", "MiB",
                "largest memory the run's traces may take; duration_s x sample_rate_Hz beyond "
                "it is refused at load",
                positive(), [](S& s) -> double& { return s.max_trace_MiB; }),
  };

  root.children = {expected,   vehicle,    spring, stops,   supply, gas,   valve,
                   controller, adaptation, ecu,    passive, solver, output};
  return root;
}

namespace {

template <class T>
void collect_paths(std::vector<std::string>& out, const Section<T>& s, const std::string& prefix) {
  for (const auto& f : s.fields) out.push_back(child_path(prefix, f.key));
  for (const auto& c : s.children) collect_paths(out, c, child_path(prefix, c.key));
}

}  // namespace

}  // namespace airsusp::io::scenario_detail

namespace airsusp::io {

using namespace scenario_detail;

std::vector<std::string> scenario_key_paths() {
  std::vector<std::string> paths;
  collect_paths(paths, scenario_schema(), "");
  for (const auto& [name, keys] : design_keys()) {
    for (const auto& key : keys) paths.push_back("design." + name + "." + key);
  }
  for (const auto& type : road_types()) {
    paths.push_back("road." + type + ".type");
    for (const auto& f : road_fields(type)) paths.push_back("road." + type + "." + f.key);
  }
  for (const auto& type : force_types()) {
    for (const auto& f : force_fields(type)) paths.push_back("body_force." + type + "." + f.key);
  }
  return paths;
}

}  // namespace airsusp::io
