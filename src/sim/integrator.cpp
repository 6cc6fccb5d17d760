#include "airsusp/sim/integrator.hpp"

#include <array>
#include <stdexcept>
#include <utility>

#include "cvode_integrator.hpp"
#include "arkode_integrator.hpp"

namespace airsusp::sim {

namespace {

/// Each method's name, in the order of kIntegrationMethods: the one list the parser, the
/// printer and the error messages read.
constexpr std::array<std::pair<IntegrationMethod, std::string_view>, 4> kMethodNames{{
    {IntegrationMethod::kCvodeBdf, "cvode_bdf"},
    {IntegrationMethod::kCvodeAdams, "cvode_adams"},
    {IntegrationMethod::kArkodeImplicit, "arkode_dirk"},
    {IntegrationMethod::kArkodeExplicit, "arkode_erk"},
}};
static_assert(kMethodNames.size() == std::size(kIntegrationMethods));

}  // namespace

std::string_view to_string(IntegrationMethod method) {
  for (const auto& [m, name] : kMethodNames) {
    if (m == method) return name;
  }
  return "unknown";
}

std::optional<IntegrationMethod> parse_integration_method(std::string_view name) {
  for (const auto& [m, n] : kMethodNames) {
    if (n == name) return m;
  }
  return std::nullopt;
}

std::string integration_method_names() {
  std::string names;
  for (const auto& entry : kMethodNames) {
    if (!names.empty()) names += ", ";
    names += entry.second;
  }
  return names;
}

std::unique_ptr<Integrator> make_integrator(const OdeSystem& system, IntegratorOptions options) {
  switch (options.method) {
    case IntegrationMethod::kCvodeBdf:
    case IntegrationMethod::kCvodeAdams:
      return std::make_unique<CvodeIntegrator>(system, std::move(options));
    case IntegrationMethod::kArkodeImplicit:
    case IntegrationMethod::kArkodeExplicit:
      return std::make_unique<ArkodeIntegrator>(system, std::move(options));
  }
  throw std::invalid_argument("make_integrator: unknown IntegrationMethod");
}

}  // namespace airsusp::sim
