#pragma once
/// What an integrator needs of a system of ordinary differential equations y' = f(t, y),
/// with optional root functions g(t, y) and an optional analytic Jacobian ∂f/∂y. Integrators
/// know nothing else of the system.

namespace airsusp::sim {

/// Return codes of `rhs` and `jacobian`: 0 success, > 0 recoverable (the integrator retries
/// with a smaller step), < 0 unrecoverable.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  virtual int root_count() const { return 0; }
  virtual int rhs(double t, const double* y, double* ydot) const = 0;
  virtual int roots(double /*t*/, const double* /*y*/, double* /*g*/) const { return 0; }

  /// Whether `jacobian` is implemented. When not, an implicit integrator approximates the
  /// Jacobian by difference quotients of `rhs` (one evaluation per state for a dense one).
  virtual bool has_jacobian() const { return false; }
  /// J = ∂f/∂y at (t, y), given f = rhs(t, y), written column-major into the n × n array J:
  /// J[i + j n] = ∂f_i/∂y_j, every entry written. Where f is only piecewise smooth, the
  /// derivative of the piece `rhs` evaluates at y.
  virtual int jacobian(double /*t*/, const double* /*y*/, const double* /*f*/,
                       double* /*J_column_major*/) const {
    return -1;
  }
};

}  // namespace airsusp::sim
