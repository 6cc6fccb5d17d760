#pragma once
/// A finite supply reservoir with its compressor (SPEC §7): slot P_r [Pa, absolute], fed by
/// the compressor between its cut-in and cut-out pressures and drained by every valve
/// connected to it. One reservoir can feed several corners.

#include "airsusp/physics/gas.hpp"
#include "airsusp/physics/reservoir.hpp"
#include "airsusp/sim/blocks/sources.hpp"

namespace airsusp::sim::blocks {

struct ReservoirSettings {
  std::string prefix;
  double abs_tol_Pa = 1.0e-4;
};

/// Port: P_r (∂/∂P_r = 1). Root: P_r at the pressure switch's threshold (cut-in while off,
/// cut-out while on).
class ReservoirBlock final : public SupplySource {
 public:
  ReservoirBlock(const physics::ReservoirParams& params, const physics::GasParams& gas,
                 ReservoirSettings settings = {});

  bool compressor_on() const { return compressor_on_; }
  /// Sets the compressor's switch (a probe of the loop at chosen conditions).
  void set_compressor_on(bool on) { compressor_on_ = on; }
  double pressure_Pa(const double* y) const override { return y[slot_]; }

  void declare(StateLayout& layout) override;
  void initial_state(double* y) const override;
  void on_start(double t, const double* y, EventSink& events) override;
  int outputs(double t, const double* y, Ports& ports, bool gradients) const override;
  int derivatives(double t, const double* y, const Ports& ports, double* ydot) const override;
  int jacobian(double t, const double* y, const Ports& ports, JacobianView J) const override;
  void roots(double t, const double* y, const Ports& ports, double* g) const override;
  EventResponse on_roots(double t, const double* y, const int* info, EventSink& events) override;
  std::optional<RunEnd> signals(double t, const double* y, const Ports& ports,
                                double* out) const override;

 private:
  physics::ReservoirParams params_;
  physics::GasParams gas_;
  ReservoirSettings settings_;
  bool compressor_on_ = false;
  int slot_ = 0;
  int root_ = 0;
  int signal_ = 0;
};

}  // namespace airsusp::sim::blocks
