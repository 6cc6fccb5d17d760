#pragma once
/// What an integrator needs of a system of ordinary differential equations y' = f(t, y),
/// with optional root functions g(t, y). Integrators know nothing else of the system.

namespace airsusp::sim {

/// Return codes of `rhs`: 0 success, > 0 recoverable (the integrator retries with a
/// smaller step), < 0 unrecoverable.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int size() const = 0;
  virtual int root_count() const { return 0; }
  virtual int rhs(double t, const double* y, double* ydot) const = 0;
  virtual int roots(double /*t*/, const double* /*y*/, double* /*g*/) const { return 0; }
};

}  // namespace airsusp::sim
