#pragma once
/// A block of a closed loop (a corner plant, a law with its filter, a spool, an ECU, a
/// reservoir): it declares its own state slots, root functions, ports and signals in the
/// loop's StateLayout and contributes, for those alone, its right-hand side, Jacobian rows,
/// root functions, events and trace signals. Blocks read one another only through ports:
/// values one block computes at an evaluation (t, y) and hands to the blocks that read it,
/// with their derivatives in the state for the Jacobian. In the spirit of a Drake diagram.
///
/// Evaluation is `const` and pure: it depends on (t, y), the ports and the block's discrete
/// state, which only the run's events change (a held command, the compressor's switch, the
/// road adaptation's mode), between integration segments, through the non-const handlers.

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "airsusp/sim/state_layout.hpp"

namespace airsusp::sim {

enum class RunStatus { kOk, kActuatorLimit, kNonPhysicalState, kSolverFailure };
const char* to_string(RunStatus status);

/// Why a run ends before its duration.
struct RunEnd {
  RunStatus status = RunStatus::kSolverFailure;
  std::string reason;
};

/// One value passed between blocks in an evaluation: v, and where the Jacobian is wanted
/// ∂v/∂y[slot] for the few slots it depends on (none: v does not depend on the state).
struct Port {
  static constexpr int kMaxTerms = 4;
  double value;
  int terms;
  std::array<int, kMaxTerms> slot;
  std::array<double, kMaxTerms> d;

  void set(double v) {
    value = v;
    terms = 0;
  }
  /// Adds ∂v/∂y[s] = derivative.
  void add_term(int s, double derivative) {
    slot[static_cast<std::size_t>(terms)] = s;
    d[static_cast<std::size_t>(terms)] = derivative;
    ++terms;
  }
};

/// The ports of one evaluation, on the evaluating call's stack.
class Ports {
 public:
  static constexpr int kMaxPorts = 32;
  Port& operator[](int i) { return ports_[static_cast<std::size_t>(i)]; }
  const Port& operator[](int i) const { return ports_[static_cast<std::size_t>(i)]; }

 private:
  std::array<Port, kMaxPorts> ports_;
};

/// A view of the loop's n × n Jacobian, column-major: J(i, j) = ∂f_i/∂y_j.
class JacobianView {
 public:
  JacobianView(double* data, int n) : data_(data), n_(n) {}
  double& operator()(int row, int column) { return data_[row + column * n_]; }
  /// Adds ∂f_row/∂v · ∂v/∂y for a port v (the chain rule through a block's input).
  void add_through(int row, double d_row_d_port, const Port& port) {
    for (int k = 0; k < port.terms; ++k) {
      (*this)(row, port.slot[static_cast<std::size_t>(k)]) +=
          d_row_d_port * port.d[static_cast<std::size_t>(k)];
    }
  }

 private:
  double* data_;
  int n_;
};

/// Something that happened in the run, for its observers.
struct RunEvent {
  enum class Kind {
    kModeSwitch,        ///< the road adaptation entered `mode` (1..4)
    kCompressorSwitch,  ///< the compressor switched `on` at `value` = P_r [Pa]
    kContactChange,     ///< the tyre `on` the road again (touch-down) or off it (lift-off)
    kPressureBelow,     ///< the air-spring pressure fell below its range (`on`) or rose back
    kPressureAbove,     ///< ... rose above its range (`on`) or fell back
  };
  Kind kind;
  double t_s = 0.0;
  bool on = false;
  int mode = 0;
  double value = 0.0;
};

/// Where blocks report events.
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void event(const RunEvent& e) = 0;
};

/// What a block asks of the run after one of its events.
struct EventResponse {
  bool restart = false;        ///< the right-hand side changed: restart the integrator
  std::optional<RunEnd> end;   ///< the run ends here
};

class Block {
 public:
  virtual ~Block() = default;

  /// Declares the block's slots, roots, ports and signals; called once, in the loop's order.
  virtual void declare(StateLayout& layout) = 0;
  /// The blocks whose ports this one reads (evaluated before it).
  virtual std::vector<const Block*> reads() const { return {}; }

  /// Its slots' values at t = 0.
  virtual void initial_state(double* /*y*/) const {}
  /// At t = 0, before the first step: what holds from the start.
  virtual void on_start(double /*t*/, const double* /*y*/, EventSink& /*events*/) {}

  /// Sets its ports at (t, y) from those of the blocks it reads; with `gradients`, their
  /// derivatives in the state too. Returns 0, or > 0 where (t, y) is not admissible.
  virtual int outputs(double /*t*/, const double* /*y*/, Ports& /*ports*/,
                      bool /*gradients*/) const {
    return 0;
  }
  /// Writes ydot for its own slots. 0 success, > 0 recoverable (a smaller step may help).
  virtual int derivatives(double /*t*/, const double* /*y*/, const Ports& /*ports*/,
                          double* /*ydot*/) const {
    return 0;
  }
  /// Whether `jacobian` is analytic for its rows.
  virtual bool has_jacobian() const { return true; }
  /// Writes its own rows of J (zeroed before). 0 success, > 0 recoverable.
  virtual int jacobian(double /*t*/, const double* /*y*/, const Ports& /*ports*/,
                       JacobianView /*J*/) const {
    return 0;
  }
  /// Its root functions at (t, y), into g[first root of the block ...].
  virtual void roots(double /*t*/, const double* /*y*/, const Ports& /*ports*/,
                     double* /*g*/) const {}
  /// The direction each of its roots is located in (+1 rising, −1 falling, 0 both), as the
  /// block's discrete state makes them now.
  virtual void root_directions(int* /*directions*/) const {}
  /// Some of its roots were found at t (info[i] = ±1 for a root crossed rising/falling).
  virtual EventResponse on_roots(double /*t*/, const double* /*y*/, const int* /*info*/,
                                 EventSink& /*events*/) {
    return {};
  }
  /// The integrator restarts at (t, y) (a breakpoint, an event): a new segment from t.
  virtual void on_restart(double /*t*/, const double* /*y*/, EventSink& /*events*/) {}
  /// The segment being integrated ends at t_stop: inputs that jump there take their value
  /// from just before the jump.
  virtual void set_segment_end(double /*t_stop*/) {}
  /// Times in (0, duration) at which its inputs are not smooth.
  virtual void breakpoints(std::vector<double>& /*times*/) const {}
  /// The next time at which its discrete state must be looked at (HUGE_VAL: none).
  virtual double next_deadline_s() const { return HUGE_VAL; }
  /// That time was reached; the integrator restarts afterwards.
  virtual void on_deadline(double /*t*/, const double* /*y*/, EventSink& /*events*/) {}
  /// A block that runs in discrete time: its rate [Hz] (0: none; sample k is at k / rate),
  /// and one sample of it at (t, y). A sample that changes the right-hand side asks for a
  /// restart.
  virtual double sample_rate_Hz() const { return 0.0; }
  virtual EventResponse on_sample_time(double /*t*/, const double* /*y*/, EventSink& /*events*/) {
    return {};
  }

  /// Its signals at an output sample (t, y), into out[first signal of the block ...]; an end
  /// where a signal cannot be given (a law without a command there).
  virtual std::optional<RunEnd> signals(double /*t*/, const double* /*y*/, const Ports& /*ports*/,
                                        double* /*out*/) const {
    return std::nullopt;
  }
  /// A few words on its state for a failure message ("with travel 0.1 m, P = 3 bar"); empty
  /// when it has nothing to add.
  virtual std::string describe_state(const double* /*y*/) const { return {}; }
};

}  // namespace airsusp::sim
