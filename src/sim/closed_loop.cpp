#include "airsusp/sim/closed_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace airsusp::sim {

namespace {

bool all_finite(const double* y, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(y[i])) return false;
  }
  return true;
}

}  // namespace

ClosedLoop::ClosedLoop(std::vector<std::unique_ptr<Block>> blocks) : blocks_(std::move(blocks)) {
  for (const auto& block : blocks_) {
    block->declare(layout_);
    has_jacobian_ = has_jacobian_ && block->has_jacobian();
  }
  if (layout_.port_count() > Ports::kMaxPorts) {
    throw std::logic_error(fmt::format("the loop has {} ports, more than the {} an evaluation holds",
                                       layout_.port_count(), Ports::kMaxPorts));
  }
  // Each block after the blocks it reads, otherwise in layout order (a stable topological
  // order: the first block whose inputs are all evaluated goes next).
  std::vector<const Block*> pending;
  for (const auto& block : blocks_) pending.push_back(block.get());
  while (!pending.empty()) {
    const auto ready = std::find_if(pending.begin(), pending.end(), [&](const Block* b) {
      const std::vector<const Block*> inputs = b->reads();
      return std::all_of(inputs.begin(), inputs.end(), [&](const Block* input) {
        return std::find(evaluation_order_.begin(), evaluation_order_.end(), input) !=
               evaluation_order_.end();
      });
    });
    if (ready == pending.end()) {
      throw std::logic_error("the loop's blocks read one another in a circle, or read a block "
                             "that is not in the loop");
    }
    evaluation_order_.push_back(*ready);
    pending.erase(ready);
  }
}

std::vector<double> ClosedLoop::initial_state() const {
  std::vector<double> y(static_cast<std::size_t>(size()), 0.0);
  for (const auto& block : blocks_) block->initial_state(y.data());
  return y;
}

int ClosedLoop::outputs(double t, const double* y, Ports& ports, bool gradients) const {
  int code = 0;
  for (const Block* block : evaluation_order_) {
    const int r = block->outputs(t, y, ports, gradients);
    if (r != 0 && code == 0) code = r;
  }
  return code;
}

int ClosedLoop::rhs(double t, const double* y, double* ydot) const {
  const int n = size();
  if (!all_finite(y, n)) return 1;
  Ports ports;
  if (const int r = outputs(t, y, ports, false)) return r;
  for (const auto& block : blocks_) {
    if (const int r = block->derivatives(t, y, ports, ydot)) return r;
  }
  return all_finite(ydot, n) ? 0 : 1;
}

int ClosedLoop::jacobian(double t, const double* y, const double* /*f*/, double* J) const {
  const int n = size();
  std::fill(J, J + n * n, 0.0);
  if (!has_jacobian_) return -1;
  if (!all_finite(y, n)) return 1;
  Ports ports;
  if (const int r = outputs(t, y, ports, true)) return r;
  for (const auto& block : blocks_) {
    if (const int r = block->jacobian(t, y, ports, JacobianView(J, n))) return r;
  }
  return all_finite(J, n * n) ? 0 : 1;
}

int ClosedLoop::roots(double t, const double* y, double* g) const {
  Ports ports;
  outputs(t, y, ports, false);
  for (const auto& block : blocks_) block->roots(t, y, ports, g);
  return 0;
}

std::optional<RunEnd> ClosedLoop::signals(double t, const double* y, double* out) const {
  Ports ports;
  outputs(t, y, ports, false);
  for (const auto& block : blocks_) {
    if (std::optional<RunEnd> end = block->signals(t, y, ports, out)) return end;
  }
  return std::nullopt;
}

std::vector<int> ClosedLoop::root_directions() const {
  std::vector<int> directions(static_cast<std::size_t>(root_count()), 0);
  for (const auto& block : blocks_) block->root_directions(directions.data());
  return directions;
}

std::string ClosedLoop::describe_state(const double* y) const {
  if (!all_finite(y, size())) return "with a state that is not finite";
  std::string text;
  for (const auto& block : blocks_) {
    const std::string part = block->describe_state(y);
    if (part.empty()) continue;
    text += text.empty() ? part : "; " + part;
  }
  return text;
}

}  // namespace airsusp::sim
