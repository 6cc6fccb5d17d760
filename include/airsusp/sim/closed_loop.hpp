#pragma once
/// A closed loop composed of blocks, as the ODE system an integrator sees: y' = f(t, y) with
/// its Jacobian and root functions assembled from each block's share. The layout (names,
/// tolerances, signals) is built once, when the loop is.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "airsusp/sim/block.hpp"
#include "airsusp/sim/ode_system.hpp"
#include "airsusp/sim/state_layout.hpp"

namespace airsusp::sim {

class ClosedLoop final : public OdeSystem {
 public:
  /// The blocks in layout order (their slots, roots and signals follow one another in this
  /// order), wired to one another before. They are evaluated in an order where each comes
  /// after the blocks it reads. Throws std::logic_error for a loop that reads in a circle or
  /// has more ports than an evaluation holds.
  explicit ClosedLoop(std::vector<std::unique_ptr<Block>> blocks);

  const StateLayout& layout() const { return layout_; }
  const std::vector<std::unique_ptr<Block>>& blocks() const { return blocks_; }

  int size() const override { return layout_.size(); }
  int root_count() const override { return layout_.root_count(); }
  int rhs(double t, const double* y, double* ydot) const override;
  int roots(double t, const double* y, double* g) const override;
  bool has_jacobian() const override { return has_jacobian_; }
  int jacobian(double t, const double* y, const double* f, double* J) const override;

  /// The state at t = 0, from each block.
  std::vector<double> initial_state() const;
  /// Every block's ports at (t, y), in evaluation order; the first failure's code.
  int outputs(double t, const double* y, Ports& ports, bool gradients) const;
  /// Every signal of the layout at an output sample (t, y), into `out`; the first block's
  /// end where a signal cannot be given.
  std::optional<RunEnd> signals(double t, const double* y, double* out) const;
  /// The root directions the blocks' discrete states give now.
  std::vector<int> root_directions() const;
  /// The blocks' description of state y, for a failure message.
  std::string describe_state(const double* y) const;

 private:
  std::vector<std::unique_ptr<Block>> blocks_;
  std::vector<const Block*> evaluation_order_;
  StateLayout layout_;
  bool has_jacobian_ = true;
};

}  // namespace airsusp::sim
